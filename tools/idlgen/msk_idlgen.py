#!/usr/bin/env python3
"""Generate the application-side wire types and their vendor adapters from idl/.

The IDL files are the single source of truth. idlc (Cyclone DDS) and fastddsgen
(Fast DDS) generate the vendor types from them; this script generates, from the
same files:

  wire/types.hpp        plain C++ structs in namespace msk::wire (no vendor types, no bus)
  wire/type_supports.hpp  the declarations of bus::type_support<T>() for the topic types
  wire_types.cpp        bus::type_support<T>() and the type registry
  wire_cyclone.cpp      conversions msk::wire <-> idlc C structs (write aliases, read copies)
  wire_fastdds.cpp      conversions msk::wire <-> fastddsgen classes (write copies, read moves)
  wire/testing.hpp      deterministic sample factories for the round-trip tests
  wire/cdr.hpp          plain CDR read_struct / write_struct per type (libs/cdr), no DDS
  wire_cdr.cpp

With --codec-only it generates only the structs and their CDR code, for IDL that is not
part of the wire contract (the Foxglove scene types the recorder writes): <prefix>/types.hpp,
<prefix>/cdr.hpp and <prefix>_cdr.cpp in the namespace given, structs need not be @final,
and every file's text is kept (as <prefix>_idl.cpp) for the schemas a recording stores.

Only the IDL subset the wire contract uses is accepted: modules, enums, @final
structs, @key members, primitive types, string, sequence<T> and fixed arrays.
Anything else is an error naming the file and line.
"""
import argparse
import pathlib
import re
import sys

PRIMS = {
    "boolean": "bool", "octet": "uint8_t", "uint8": "uint8_t", "int8": "int8_t", "char": "char",
    "int16": "int16_t", "uint16": "uint16_t", "short": "int16_t",
    "int32": "int32_t", "uint32": "uint32_t", "long": "int32_t",
    "int64": "int64_t", "uint64": "uint64_t",
    "float": "float", "double": "double",
}


class IdlError(Exception):
    pass


class Field:
    def __init__(self, name, kind, elem, dims, key):
        self.name, self.kind, self.elem, self.dims, self.key = name, kind, elem, dims, key
        # kind: prim | string | enum | struct | seq ; elem: type name (seq element for seq)


class Struct:
    def __init__(self, name, fields, src):
        self.name, self.fields, self.src = name, fields, src

    @property
    def keyed(self):
        return any(f.key for f in self.fields)


def strip_comments(text):
    text = re.sub(r"/\*.*?\*/", lambda m: "\n" * m.group(0).count("\n"), text, flags=re.S)
    return re.sub(r"//[^\n]*", "", text)


def parse(files, require_final=True):
    enums, structs, order = {}, {}, []
    seen = set()

    def parse_file(path):
        path = pathlib.Path(path).resolve()
        if path in seen:
            return
        seen.add(path)
        text = strip_comments(path.read_text())
        for inc in re.findall(r'^\s*#include\s+"([^"]+)"', text, flags=re.M):
            parse_file(path.parent / inc)
        body = re.sub(r"^\s*#[^\n]*", "", text, flags=re.M)
        for m in re.finditer(r"enum\s+(\w+)\s*\{([^}]*)\}\s*;", body):
            enums[m.group(1)] = [e.strip() for e in m.group(2).split(",") if e.strip()]
        for m in re.finditer(r"(@final\s+)?struct\s+(\w+)\s*\{([^}]*)\}\s*;", body):
            line = body[: m.start()].count("\n") + 1
            if require_final and not m.group(1):
                raise IdlError(f"{path}:{line}: struct {m.group(2)} must be @final (interop)")
            fields = [parse_field(decl.strip(), path, line) for decl in m.group(3).split(";") if decl.strip()]
            structs[m.group(2)] = Struct(m.group(2), fields, path.name)
            order.append(m.group(2))

    def parse_field(decl, path, line):
        key = decl.startswith("@key")
        decl = decl.removeprefix("@key").strip()
        m = re.fullmatch(r"(sequence\s*<\s*(\w+)\s*>|\w+)\s+(\w+)((?:\s*\[\s*\d+\s*\])*)", decl)
        if not m:
            raise IdlError(f"{path}:{line}: unsupported member declaration '{decl}'")
        dims = [int(d) for d in re.findall(r"\d+", m.group(4))]
        if m.group(2):
            return Field(m.group(3), "seq", m.group(2), dims, key)
        t = m.group(1)
        kind = "prim" if t in PRIMS else "string" if t == "string" else "enum" if t in enums else "struct"
        if kind == "struct" and t not in structs:
            raise IdlError(f"{path}:{line}: unknown type '{t}'")
        return Field(m.group(3), kind, t, dims, key)

    for f in files:
        parse_file(f)
    return enums, structs, order


def kind_of(t, enums):
    return "prim" if t in PRIMS else "string" if t == "string" else "enum" if t in enums else "struct"


def cpp_scalar(t):
    return PRIMS.get(t) or ("std::string" if t == "string" else t)


def cpp_type(f):
    if f.kind == "seq":
        return f"std::vector<{cpp_scalar(f.elem)}>"
    base = cpp_scalar(f.elem)
    for d in reversed(f.dims):
        base = f"std::array<{base}, {d}>"
    return base


def gen_types_hpp(enums, structs, order, ns="msk::wire"):
    out = ["// Generated by tools/idlgen/msk_idlgen.py. Do not edit.",
           "#pragma once", "#include <array>", "#include <cstdint>", "#include <string>",
           "#include <vector>", "",
           f"namespace {ns} {{", ""]
    for name, values in enums.items():
        out.append(f"enum class {name} : uint32_t {{ {', '.join(values)} }};")
    out.append("")
    for name in order:
        s = structs[name]
        out.append(f"struct {name} {{")
        for f in s.fields:
            init = "{}" if f.kind != "enum" else f"{{{f.elem}::{enums[f.elem][0]}}}"
            out.append(f"  {cpp_type(f)} {f.name}{init};")
        out.append(f"  bool operator==(const {name}&) const = default;")
        out.append("};")
        out.append("")
    out.append(f"}}  // namespace {ns}")
    return "\n".join(out) + "\n"


def gen_type_supports_hpp(structs, order):
    """The declarations of bus::type_support<T>() for the topic types (defined in wire_types.cpp).

    Kept out of wire/types.hpp so the types themselves depend on nothing of the bus."""
    out = ["// Generated by tools/idlgen/msk_idlgen.py. Do not edit.",
           "#pragma once", "#include <bus/type_support.hpp>", "#include <wire/types.hpp>", "",
           "namespace bus {"]
    for name in order:
        if structs[name].keyed:
            out.append(f"template <> const TypeSupport& type_support<msk::wire::{name}>();")
    out.append("}  // namespace bus")
    return "\n".join(out) + "\n"


def gen_cdr_hpp(order, ns, prefix, texts=False):
    out = ["// Generated by tools/idlgen/msk_idlgen.py. Do not edit.",
           "#pragma once", f"#include <{prefix}/types.hpp>", "", "#include <cdr/stream.hpp>", "",
           "#include <string_view>", "",
           f"namespace {ns} {{", "// Plain CDR of each type, member by member (libs/cdr: msk::cdr::decode / encode)."]
    if texts:
        out.append("/// The text of the IDL file named `file` (e.g. \"x.idl\"), or empty when there is none.")
        out.append("std::string_view idl_file_text(std::string_view file) noexcept;")
    for name in order:
        out.append(f"void read_struct(msk::cdr::Reader& in, {name}& v);")
        out.append(f"void write_struct(msk::cdr::Writer& out, const {name}& v);")
    out.append(f"}}  // namespace {ns}")
    return "\n".join(out) + "\n"


def gen_cdr_cpp(structs, order, ns, prefix):
    out = ["// Generated by tools/idlgen/msk_idlgen.py. Do not edit.",
           f"#include <{prefix}/cdr.hpp>", "", f"namespace {ns} {{"]
    for name in order:
        fields = structs[name].fields
        out.append(f"void read_struct([[maybe_unused]] msk::cdr::Reader& in, [[maybe_unused]] {name}& v) {{")
        out += [f"  msk::cdr::read(in, v.{f.name});" for f in fields]
        out.append("}")
        out.append(f"void write_struct([[maybe_unused]] msk::cdr::Writer& out, [[maybe_unused]] const {name}& v) {{")
        out += [f"  msk::cdr::write(out, v.{f.name});" for f in fields]
        out.append("}")
    out.append(f"}}  // namespace {ns}")
    return "\n".join(out) + "\n"


def gen_idl_texts(idl_texts, ns):
    out = ["// Generated by tools/idlgen/msk_idlgen.py. Do not edit.", "#include <string_view>", "",
           f"namespace {ns} {{", "std::string_view idl_file_text(std::string_view file) noexcept {"]
    for fname, text in idl_texts.items():
        out.append(f"  if (file == \"{fname}\") return R\"msk_idl({text})msk_idl\";")
    out.append("  return {};")
    out.append("}")
    out.append(f"}}  // namespace {ns}")
    return "\n".join(out) + "\n"


def topic_types(structs, order):
    return [n for n in order if structs[n].keyed]


def gen_types_cpp(structs, order, idl_texts):
    tops = topic_types(structs, order)
    out = ["// Generated by tools/idlgen/msk_idlgen.py from idl/. Do not edit.",
           "#include <wire/type_supports.hpp>", "", "#include <algorithm>", "#include <array>", "#include <string_view>", "",
           "namespace bus::detail {"]
    for n in tops:
        out.append(f"extern const CycloneTypeOps* const cyclone_ops_{n};")
        out.append(f"extern const FastddsTypeOps* const fastdds_ops_{n};")
    out.append("}  // namespace bus::detail")
    out.append("")
    out.append("namespace {")
    for fname, text in idl_texts.items():
        ident = re.sub(r"\W", "_", fname)
        out.append(f"constexpr std::string_view idl_{ident} = R\"msk_idl({text})msk_idl\";")
    out.append("}  // namespace")
    out.append("")
    out.append("namespace bus {")
    out.append("// fastddsgen sizes its key buffer for strings of at most 255 characters.")
    out.append("constexpr size_t kMaxKeyLength = 255;")
    out.append("")
    for n in tops:
        s = structs[n]
        ident = re.sub(r"\W", "_", s.src)
        keys = ", ".join(f'"{f.name}"' for f in s.fields if f.key)
        out.append(f"template <> const TypeSupport& type_support<msk::wire::{n}>() {{")
        out.append(f"  static const TypeSupport support{{.type_name = \"msk::{n}\", .keyed = true,")
        out.append(f"      .idl_file = \"{s.src}\", .idl_text = idl_{ident},")
        out.append(f"      .max_key_length = kMaxKeyLength, .longest_key = [](const void* p) -> size_t {{")
        out.append(f"        [[maybe_unused]] const auto& s = *static_cast<const msk::wire::{n}*>(p);")
        key_sizes = [f"s.{f.name}.size()" for f in s.fields if f.key and f.kind == "string"]
        out.append(f"        return std::max<size_t>({{{', '.join(key_sizes) or '0'}}});")
        out.append(f"      }},")
        out.append(f"      .cyclone = detail::cyclone_ops_{n}, .fastdds = detail::fastdds_ops_{n}}};")
        out.append("  return support;")
        out.append("}")
    out.append("")
    out.append("std::span<const TypeSupport* const> all_type_supports() {")
    out.append(f"  static const std::array<const TypeSupport*, {len(tops)}> all{{")
    out.append(",\n".join(f"      &type_support<msk::wire::{n}>()" for n in tops))
    out.append("  };")
    out.append("  return all;")
    out.append("}")
    out.append("")
    out.append("std::string_view idl_file_text(std::string_view file) noexcept {")
    for fname in idl_texts:
        ident = re.sub(r"\W", "_", fname)
        out.append(f"  if (file == \"{fname}\") return idl_{ident};")
    out.append("  return {};")
    out.append("}")
    out.append("}  // namespace bus")
    return "\n".join(out) + "\n"


def gen_converters(structs, order, to_sig, from_sig, to_field, from_field):
    """Declarations, then definitions, of the to/from converters of every struct."""
    out = []
    for n in order:
        out += [to_sig(n) + ";", from_sig(n) + ";"]
    out.append("")
    for n in order:
        for sig, field in ((to_sig, to_field), (from_sig, from_field)):
            out.append(sig(n) + " {")
            for f in structs[n].fields:
                out += ["  " + line for line in field(f)]
            out.append("}")
        out.append("")
    return out


# ---------------------------------------------------------------- Cyclone (C structs)

def c_name(t):
    return f"msk_{t}"


def gen_cyclone(enums, structs, order, headers):
    out = ["// Generated by tools/idlgen/msk_idlgen.py from idl/. Do not edit.",
           "#include <wire/types.hpp>", "#include \"cyclone/type_ops.hpp\"", ""]
    out += [f'#include "{h}"' for h in headers]
    out += ["", "#include <cstring>", "", "namespace {", "using bus::detail::CycloneArena;", ""]
    out += gen_converters(
        structs, order,
        to_sig=lambda n: f"void to_c(const msk::wire::{n}& a, {c_name(n)}& c, [[maybe_unused]] CycloneArena& arena)",
        from_sig=lambda n: f"void from_c(const {c_name(n)}& c, msk::wire::{n}& a)",
        to_field=lambda f: c_to_field(f, enums), from_field=lambda f: c_from_field(f, enums))
    out.append("}  // namespace")
    out.append("")
    out.append("namespace bus::detail {")
    for n in topic_types(structs, order):
        out.append(f"static const CycloneTypeOps cyclone_ops_{n}_def{{")
        out.append(f"    .descriptor = &{c_name(n)}_desc, .c_sample_size = sizeof({c_name(n)}),")
        out.append(f"    .to_c = [](const void* a, void* c, CycloneArena& arena) {{ to_c(*static_cast<const msk::wire::{n}*>(a), *static_cast<{c_name(n)}*>(c), arena); }},")
        out.append(f"    .from_c = [](const void* c, void* a) {{ from_c(*static_cast<const {c_name(n)}*>(c), *static_cast<msk::wire::{n}*>(a)); }},")
        out.append(f"    .to_c_default = [](void* c, CycloneArena& arena) {{ static const msk::wire::{n} empty{{}}; to_c(empty, *static_cast<{c_name(n)}*>(c), arena); }}}};")
        out.append(f"extern const CycloneTypeOps* const cyclone_ops_{n} = &cyclone_ops_{n}_def;")
    out.append("}  // namespace bus::detail")
    return "\n".join(out) + "\n"


def c_to_field(f, enums):
    a, c = f"a.{f.name}", f"c.{f.name}"
    if f.kind == "seq":
        k = kind_of(f.elem, enums)
        lines = [f"{c}._length = {c}._maximum = static_cast<uint32_t>({a}.size());", f"{c}._release = false;"]
        if k == "prim" and f.elem != "boolean":
            lines.append(f"{c}._buffer = const_cast<{PRIMS[f.elem]}*>({a}.data());")
        elif k == "prim":
            lines += [f"{c}._buffer = arena.array<bool>({a}.size());",
                      f"for (size_t i = 0; i < {a}.size(); ++i) {c}._buffer[i] = {a}[i];"]
        elif k == "string":
            lines += [f"{c}._buffer = arena.array<char*>({a}.size());",
                      f"for (size_t i = 0; i < {a}.size(); ++i) {c}._buffer[i] = const_cast<char*>({a}[i].c_str());"]
        elif k == "enum":
            lines += [f"{c}._buffer = arena.array<{c_name(f.elem)}>({a}.size());",
                      f"for (size_t i = 0; i < {a}.size(); ++i) {c}._buffer[i] = static_cast<{c_name(f.elem)}>({a}[i]);"]
        else:
            lines += [f"{c}._buffer = arena.array<{c_name(f.elem)}>({a}.size());",
                      f"for (size_t i = 0; i < {a}.size(); ++i) to_c({a}[i], {c}._buffer[i], arena);"]
        return lines
    if f.dims:
        return [f"static_assert(sizeof({c}) == sizeof({a}));", f"std::memcpy({c}, {a}.data(), sizeof({c}));"]
    if f.kind == "prim":
        return [f"{c} = {a};"]
    if f.kind == "string":
        return [f"{c} = const_cast<char*>({a}.c_str());"]
    if f.kind == "enum":
        return [f"{c} = static_cast<{c_name(f.elem)}>({a});"]
    return [f"to_c({a}, {c}, arena);"]


def c_from_field(f, enums):
    a, c = f"a.{f.name}", f"c.{f.name}"
    if f.kind == "seq":
        k = kind_of(f.elem, enums)
        if k == "prim":
            return [f"{a}.assign({c}._buffer, {c}._buffer + {c}._length);"]
        if k == "string":
            return [f"{a}.resize({c}._length);",
                    f"for (uint32_t i = 0; i < {c}._length; ++i) {a}[i] = {c}._buffer[i] ? {c}._buffer[i] : \"\";"]
        if k == "enum":
            return [f"{a}.resize({c}._length);",
                    f"for (uint32_t i = 0; i < {c}._length; ++i) {a}[i] = static_cast<msk::wire::{f.elem}>({c}._buffer[i]);"]
        return [f"{a}.resize({c}._length);",
                f"for (uint32_t i = 0; i < {c}._length; ++i) from_c({c}._buffer[i], {a}[i]);"]
    if f.dims:
        return [f"std::memcpy({a}.data(), {c}, sizeof({c}));"]
    if f.kind == "prim":
        return [f"{a} = {c};"]
    if f.kind == "string":
        return [f"{a} = {c} ? {c} : \"\";"]
    if f.kind == "enum":
        return [f"{a} = static_cast<msk::wire::{f.elem}>({c});"]
    return [f"from_c({c}, {a});"]


# ---------------------------------------------------------------- Fast DDS (C++ classes)

def gen_fastdds(enums, structs, order, headers):
    out = ["// Generated by tools/idlgen/msk_idlgen.py from idl/. Do not edit.",
           "#include <wire/types.hpp>", "#include \"fastdds/type_ops.hpp\"", ""]
    out += [f'#include "{h}"' for h in headers]
    out += ["", "namespace {", ""]
    out += gen_converters(
        structs, order,
        to_sig=lambda n: f"void to_fd(const msk::wire::{n}& a, msk::{n}& d)",
        from_sig=lambda n: f"void from_fd(msk::{n}& d, msk::wire::{n}& a)",
        to_field=lambda f: fd_to_field(f, enums), from_field=lambda f: fd_from_field(f, enums))
    out.append("}  // namespace")
    out.append("")
    out.append("namespace bus::detail {")
    for n in topic_types(structs, order):
        out.append(f"static const FastddsTypeOps fastdds_ops_{n}_def{{")
        out.append(f"    .make_type = []() -> eprosima::fastdds::dds::TopicDataType* {{ return new msk::{n}PubSubType(); }},")
        out.append(f"    .create_sample = []() -> void* {{ return new msk::{n}(); }},")
        out.append(f"    .destroy_sample = [](void* d) {{ delete static_cast<msk::{n}*>(d); }},")
        out.append(f"    .to_fd = [](const void* a, void* d) {{ to_fd(*static_cast<const msk::wire::{n}*>(a), *static_cast<msk::{n}*>(d)); }},")
        out.append(f"    .from_fd = [](void* d, void* a) {{ from_fd(*static_cast<msk::{n}*>(d), *static_cast<msk::wire::{n}*>(a)); }}}};")
        out.append(f"extern const FastddsTypeOps* const fastdds_ops_{n} = &fastdds_ops_{n}_def;")
    out.append("}  // namespace bus::detail")
    return "\n".join(out) + "\n"


def fd_to_field(f, enums):
    a, d = f"a.{f.name}", f"d.{f.name}()"
    if f.kind == "seq":
        k = kind_of(f.elem, enums)
        if k in ("prim", "string"):
            return [f"{d} = {a};"]
        if k == "enum":
            return [f"{d}.resize({a}.size());",
                    f"for (size_t i = 0; i < {a}.size(); ++i) {d}[i] = static_cast<msk::{f.elem}>({a}[i]);"]
        return [f"{d}.resize({a}.size());", f"for (size_t i = 0; i < {a}.size(); ++i) to_fd({a}[i], {d}[i]);"]
    if f.kind in ("prim", "string") or f.dims:
        return [f"{d} = {a};"]
    if f.kind == "enum":
        return [f"{d} = static_cast<msk::{f.elem}>({a});"]
    return [f"to_fd({a}, {d});"]


def fd_from_field(f, enums):
    a, d = f"a.{f.name}", f"d.{f.name}()"
    if f.kind == "seq":
        k = kind_of(f.elem, enums)
        if k in ("prim", "string"):
            return [f"{a} = std::move({d});"]
        if k == "enum":
            return [f"{a}.resize({d}.size());",
                    f"for (size_t i = 0; i < {d}.size(); ++i) {a}[i] = static_cast<msk::wire::{f.elem}>({d}[i]);"]
        return [f"{a}.resize({d}.size());", f"for (size_t i = 0; i < {d}.size(); ++i) from_fd({d}[i], {a}[i]);"]
    if f.kind == "string":
        return [f"{a} = std::move({d});"]
    if f.kind == "prim" or f.dims:
        return [f"{a} = {d};"]
    if f.kind == "enum":
        return [f"{a} = static_cast<msk::wire::{f.elem}>({d});"]
    return [f"from_fd({d}, {a});"]


# ---------------------------------------------------------------- test samples

def gen_testing(enums, structs, order):
    out = ["// Generated by tools/idlgen/msk_idlgen.py from idl/. Do not edit.",
           "// Deterministic, fully populated samples for the round-trip tests.",
           "#pragma once", "#include <wire/types.hpp>", "", "#include <cstddef>", "#include <string>", "",
           "namespace msk::wire::testing {", "",
           "/// Fills a sample of T from seed; bulk sequences get `bulk` elements.",
           "template <class T> T make_sample(uint32_t seed, size_t bulk = 3);", "",
           "namespace detail {",
           "inline double value(uint32_t seed, size_t i) { return static_cast<double>(seed) * 0.5 + static_cast<double>(i) * 0.25 + 0.125; }",
           "inline std::string text(uint32_t seed, size_t i) { return \"s\" + std::to_string(seed) + \"_\" + std::to_string(i); }",
           "}  // namespace detail", ""]
    for n in order:
        out.append(f"template <> inline {n} make_sample<{n}>([[maybe_unused]] uint32_t seed, [[maybe_unused]] size_t bulk) {{")
        out.append(f"  {n} s;")
        for i, f in enumerate(structs[n].fields):
            out += ["  " + l for l in sample_field(f, i, enums)]
        out.append("  return s;")
        out.append("}")
        out.append("")
    out.append("/// The topic types of the wire contract, for typed tests.")
    out.append("#define MSK_WIRE_TOPIC_TYPES " + ", ".join(f"msk::wire::{n}" for n in topic_types(structs, order)))
    out.append("}  // namespace msk::wire::testing")
    return "\n".join(out) + "\n"


def scalar_expr(t, i_expr, enums):
    k = kind_of(t, enums)
    if k == "prim":
        if t == "boolean":
            return f"((seed + {i_expr}) % 2 == 1)"
        return f"static_cast<{PRIMS[t]}>(detail::value(seed, {i_expr}) * 4)"
    if k == "string":
        return f"detail::text(seed, {i_expr})"
    if k == "enum":
        return f"static_cast<{t}>((seed + {i_expr}) % {len(enums[t])})"
    return f"make_sample<{t}>(seed + static_cast<uint32_t>({i_expr}), 2)"


def sample_field(f, i, enums):
    if f.kind == "seq":
        return [f"for (size_t i = 0; i < bulk; ++i) s.{f.name}.push_back({scalar_expr(f.elem, f'i + {i}', enums)});"]
    if f.dims:
        return [f"for (size_t i = 0; i < s.{f.name}.size(); ++i) s.{f.name}[i] = {scalar_expr(f.elem, f'i + {i}', enums)};"]
    return [f"s.{f.name} = {scalar_expr(f.elem, str(i), enums)};"]


def gen_null_ops(structs, order, vendor, ops_type):
    out = ["// Generated by tools/idlgen/msk_idlgen.py: this build has no " + vendor + " backend.",
           "#include <bus/type_support.hpp>", "", "namespace bus::detail {"]
    for n in topic_types(structs, order):
        out.append(f"extern const {ops_type}* const {vendor}_ops_{n} = nullptr;")
    out.append("}  // namespace bus::detail")
    return "\n".join(out) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, help="output directory")
    ap.add_argument("--codec-only", metavar="PREFIX",
                    help="only the structs and their CDR code, as PREFIX/types.hpp, PREFIX/cdr.hpp, PREFIX_cdr.cpp")
    ap.add_argument("--namespace", default="msk::wire", help="C++ namespace of the generated types")
    ap.add_argument("idl", nargs="+")
    args = ap.parse_args()
    try:
        enums, structs, order = parse(args.idl, require_final=not args.codec_only)
    except (IdlError, OSError) as e:
        print(f"msk_idlgen: {e}", file=sys.stderr)
        return 1
    out = pathlib.Path(args.out)
    texts = {pathlib.Path(p).name: pathlib.Path(p).read_text() for p in args.idl}
    if args.codec_only:
        prefix, ns = args.codec_only, args.namespace
        files = {
            f"{prefix}/types.hpp": gen_types_hpp(enums, structs, order, ns),
            f"{prefix}/cdr.hpp": gen_cdr_hpp(order, ns, prefix, texts=True),
            f"{prefix}_cdr.cpp": gen_cdr_cpp(structs, order, ns, prefix),
            f"{prefix}_idl.cpp": gen_idl_texts(texts, ns),
        }
        return write_files(out, files)
    stems = [pathlib.Path(p).stem for p in args.idl]
    files = {
        "wire/cdr.hpp": gen_cdr_hpp(order, "msk::wire", "wire"),
        "wire_cdr.cpp": gen_cdr_cpp(structs, order, "msk::wire", "wire"),
        "wire/types.hpp": gen_types_hpp(enums, structs, order),
        "wire/type_supports.hpp": gen_type_supports_hpp(structs, order),
        "wire/testing.hpp": gen_testing(enums, structs, order),
        "wire_types.cpp": gen_types_cpp(structs, order, texts),
        "wire_cyclone.cpp": gen_cyclone(enums, structs, order, [f"{s}.h" for s in stems]),
        "wire_fastdds.cpp": gen_fastdds(enums, structs, order, [f"{s}PubSubTypes.h" for s in stems]),
        "wire_null_cyclone.cpp": gen_null_ops(structs, order, "cyclone", "CycloneTypeOps"),
        "wire_null_fastdds.cpp": gen_null_ops(structs, order, "fastdds", "FastddsTypeOps"),
    }
    return write_files(out, files)


def write_files(out, files):
    """Writes each generated file unless it already holds that text (so nothing rebuilds)."""
    for rel, text in files.items():
        p = out / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        if not p.exists() or p.read_text() != text:
            p.write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
