#pragma once
/// \file The scheduling priority of a node's per-frame compute workers (a muscle's deformation,
/// its fibres). On a PC whose cores they fill, the stages whose latency is the product (fusion,
/// the bus's receive threads, the viewer) must not wait behind them for a time slice: workers
/// run at a lower priority, and still get every cycle no other thread wants.

namespace msk::runtime {

/// The nice increment of a compute worker over its process's other threads.
constexpr int kWorkerNiceIncrement = 10;

/// Lowers the calling thread's priority by kWorkerNiceIncrement (Linux: the nice value of the
/// thread alone, not of its process). Call it first thing on the worker's own thread. Returns
/// false, leaving the priority as it was, when the system refuses; never throws.
bool lower_worker_priority() noexcept;

}  // namespace msk::runtime
