#!/usr/bin/env python3
"""How often each STRING is in a capture's bytes, in clear text: clear_text.py PCAP [--outside-permissions] STRING...

Prints one count per string, in order. --outside-permissions leaves out the DDS Security
permissions documents (XML from <?xml to </dds>) that the authentication handshake carries in
clear text by the specification: they list the topics an identity may use.
"""
import re
import sys

args = sys.argv[1:]
data = open(args.pop(0), "rb").read()
if args and args[0] == "--outside-permissions":
    args.pop(0)
    data = re.sub(rb"<\?xml.*?</dds>", b"", data, flags=re.S)
for s in args:
    print(data.count(s.encode()))
