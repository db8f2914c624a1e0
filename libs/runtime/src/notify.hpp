#pragma once
// Tells systemd (a unit of Type=notify) about the service's state: the sd_notify protocol,
// one datagram to the socket named by $NOTIFY_SOCKET. Nothing happens without that variable.

namespace msk::runtime::detail {

/// Sends `state` ("READY=1", "STOPPING=1", "STATUS=...") to $NOTIFY_SOCKET; never throws, and
/// a failure is ignored (supervision goes on through status/services).
void notify_supervisor(const char* state) noexcept;

}  // namespace msk::runtime::detail
