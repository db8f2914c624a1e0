// msk-motion-source: streams a marker trial (TRC, C3D, the phantom's walk, or an OpenSim .mot
// played through a model's joints) as live motion on motion/marker_set and motion/markers.
#include <fusion/source/inputs.hpp>
#include <fusion/source/motion_source.hpp>
#include <fusion/source/perturb.hpp>

#include <bus/errors.hpp>
#include <bus/participant.hpp>
#include <cli/bus_flags.hpp>
#include <io/error.hpp>
#include <model/errors.hpp>
#include <runtime/run_loop.hpp>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <thread>

int main(int argc, char** argv) {
  namespace src = msk::fusion::source;
  CLI::App app{"msk-motion-source: stream a marker trial as live motion on motion/marker_set and motion/markers"};
  src::InputOptions in;
  src::StreamOptions stream;
  src::SourceOptions source;
  msk::cli::BusFlags b;
  std::string subject;
  size_t wait_subscribers = 0;
  double wait_timeout_s = 30, settle_s = 0.5, linger_s = 1.0;
  bool quiet = false;
  app.add_option("--trc", in.trc, "TRC marker file");
  app.add_option("--c3d", in.c3d, "C3D marker file");
  app.add_flag("--phantom", in.phantom, "the built-in phantom's walk; with --mot: the phantom model");
  app.add_option("--noise-mm", in.noise_mm, "phantom walk: marker noise amplitude per coordinate (mm)");
  app.add_option("--gap-every", in.gap_every, "phantom walk: one marker missing every N frames (0: none)");
  app.add_option("--phantom-frames", in.phantom_frames, "phantom walk: frames (default 240 at 100 Hz)");
  src::MarkerPerturbation perturbation;
  std::vector<std::string> swaps;
  app.add_option("--drop-fraction", perturbation.drop_fraction,
                 "remove each marker sample with this probability (0..1), as occlusions would")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--drop-seed", perturbation.seed, "seed of --drop-fraction's draws (the same seed, the same samples)");
  app.add_option("--swap", swaps,
                 "A,B:FIRST:COUNT: markers A and B trade places in trial rows FIRST..FIRST+COUNT-1, as a labelling "
                 "error would (repeatable)");
  app.add_option(
      "--mot", in.mot,
      "OpenSim .mot coordinates played through the model's joints (--phantom, --manifest, --bundle or --osim); "
      "the model's landmarks are the markers");
  app.add_option("--manifest", in.manifest, "with --mot: atlas manifest (.textproto) of the model");
  app.add_option("--data-root", in.data_root, "the manifest's data root (default $MSK_DATA_ROOT)");
  app.add_option("--bundle", in.bundle, "with --mot: model bundle (.mskb)");
  app.add_option("--osim", in.osim,
                 "with --mot: an OpenSim model, the .mot played through its own kinematics (every coordinate, "
                 "translations and splines included) and its markers as the markers");
  app.add_option("--mot-rate", in.mot_rate_hz, "with --mot: frame rate (Hz) instead of the one the times give");
  app.add_option("--subject", subject,
                 "subject key of the samples (default: the model's subject for --phantom/--mot, else the file stem)");
  app.add_option("--rate", stream.speed, "multiple of the trial's rate: 1 real time, 2 twice as fast")
      ->check(CLI::PositiveNumber);
  app.add_flag("--fast", source.fast, "as fast as the readers take them (reliable keep-all writer, no sleeping)");
  app.add_flag("--loop", stream.schedule.loop, "start over after the last frame (frame_index keeps increasing)");
  app.add_option("--start-frame", stream.schedule.start_frame, "first trial row sent (0-based, inclusive)");
  app.add_option("--end-frame", stream.schedule.end_frame, "row after the last one sent (0-based, exclusive)");
  app.add_option("--frames", stream.schedule.max_frames, "stop after this many frames in all (0: no limit)");
  app.add_option("--depth", source.stream_depth, "keep-last depth of the motion/markers writer (not with --fast)");
  app.add_option("--wait-subscribers", wait_subscribers, "wait for this many readers on motion/markers first");
  app.add_option("--wait-timeout", wait_timeout_s, "seconds to wait for them (exit 3 on timeout)");
  app.add_option("--settle", settle_s,
                 "with --wait-subscribers: seconds to wait after they matched before the first frame (a reader "
                 "may match the writer later than the writer matched it, and a volatile reader loses what came "
                 "before)");
  app.add_option("--linger", linger_s, "seconds to stay on the bus after the last frame, so it is delivered");
  b.add_to(app);
  app.add_flag("--quiet", quiet, "print only errors");
  CLI11_PARSE(app, argc, argv);
  msk::runtime::install_stop_signals();
  try {
    src::LoadedInput input = src::load_input(in);
    for (const auto& text : swaps) perturbation.swaps.push_back(src::parse_marker_swap(text));
    for (auto& note : src::perturb_markers(input.trial, perturbation)) input.notes.push_back(std::move(note));
    if (!quiet)
      for (const auto& note : input.notes) std::fprintf(stderr, "msk-motion-source: %s\n", note.c_str());
    // Bad ranges and rates fail before anything joins the bus.
    src::FrameSchedule(input.trial.frame_count(), stream.schedule);
    src::frame_offset(1, input.trial.frame_rate_hz, stream.speed);
    source.subject = subject.empty() ? input.subject : subject;
    source.source = input.source;
    const bus::ParticipantOptions po = b.participant("msk-motion-source");
    bus::Participant participant(po);
    src::MotionSource motion(participant, std::move(input.trial), source);
    const auto& set = motion.marker_set();
    if (!quiet)
      std::printf("msk-motion-source: '%s' %zu markers at %g Hz, %lld frames from %s on domain %u\n",
                  set.subject.c_str(), set.names.size(), set.frame_rate_hz,
                  static_cast<long long>(motion.trial().frame_count()), set.source.c_str(), po.domain);
    std::fflush(stdout);  // readers of a piped log need the frame count before streaming starts
    if (wait_subscribers > 0 &&
        !motion.wait_for_subscribers(wait_subscribers,
                                     std::chrono::milliseconds(static_cast<int64_t>(wait_timeout_s * 1000)))) {
      std::fprintf(stderr, "msk-motion-source: %zu of %zu readers on %s after %g s\n", motion.subscribers(),
                   wait_subscribers, src::topics::markers, wait_timeout_s);
      return 3;
    }
    if (wait_subscribers > 0 && settle_s > 0)
      std::this_thread::sleep_for(std::chrono::duration<double>(std::min(settle_s, 60.0)));
    std::fflush(stdout);
    const src::StreamReport r = motion.stream(stream, &msk::runtime::stop_flag());
    if (!quiet) {
      std::printf(
          "msk-motion-source: sent %llu frames (index %llu..%llu, %llu loops, %llu gaps, %llu sanitised, "
          "%llu late) in %.3f s%s\n",
          static_cast<unsigned long long>(r.frames_sent), static_cast<unsigned long long>(r.first_frame_index),
          static_cast<unsigned long long>(r.last_frame_index), static_cast<unsigned long long>(r.loops),
          static_cast<unsigned long long>(r.gaps), static_cast<unsigned long long>(r.sanitised),
          static_cast<unsigned long long>(r.late_frames), r.elapsed_s, r.stopped ? " (stopped)" : "");
      std::fflush(stdout);
    }
    const auto linger_end = std::chrono::steady_clock::now() + std::chrono::duration<double>(linger_s);
    while (!msk::runtime::stop_requested() && std::chrono::steady_clock::now() < linger_end)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    motion.status().stop();
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "msk-motion-source: %s\n", e.what());
    return 1;
  }
}
