#pragma once
/// \file Replay timing: a recording of marker frames at a fixed rate, written with the
/// BagWriter on exact scheduled times, played by the Player at rate 1 onto the bus with a
/// reader attached. The player's own timing error and the gaps the reader sees.
#include "config.hpp"

namespace bench {

/// Records c.replay_count frames at c.replay_rate_hz, plays them back and prints the player's
/// timing error (p50, p99, max) and the reader's gap error (p99, with p50 and max).
/// `rig` serializes the frames; the playback runs in participants of its own.
/// \throws std::runtime_error when the reader does not get every frame in time.
void run_replay_bench(const RecorderBenchConfig& c, Rig& rig);

}  // namespace bench
