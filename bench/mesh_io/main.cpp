// msk-bench-mesh-io: mesh file throughput, one JSON object per line on stdout.
//
//   vtp_write_mb_per_s  (mode raw | zlib)  encode + write a .vtp of a synthetic torus
//   vtp_read_mb_per_s   (mode raw | zlib)  read + decode it back
//   lhdl_load_s                            read all eleven LHDL .vtk meshes (when present)
//
// MB are the file's bytes (10^6); each figure is the median of --repeat runs. Files go to a
// temporary folder (page cache; no fsync). --quick: a small mesh and one run (CI smoke test).
#include <io/mesh_file.hpp>
#include <io/vtp.hpp>

#include "json_line.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <functional>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace {

struct Options {
  int nu = 520;  // 520 × 500 = 260 000 vertices, 520 000 triangles
  int nv = 500;
  int repeat = 7;
  std::filesystem::path data_root;
};

void usage() {
  std::fprintf(stderr,
               "usage: msk-bench-mesh-io [--quick] [--repeat N] [--grid NU NV] [--data-root DIR]\n"
               "  --quick       20K-vertex mesh, one run (a smoke test)\n"
               "  --repeat N    runs per figure, median reported (default 7)\n"
               "  --grid NU NV  torus resolution (default 520 500: 260K vertices)\n"
               "  --data-root   folder holding lhdl-hip/ (default $MSK_DATA_ROOT, else ../shared/data)\n");
}

bool parse_args(int argc, char** argv, Options& o) {
  const char* env = std::getenv("MSK_DATA_ROOT");
  o.data_root = env != nullptr ? env : MSK_BENCH_DATA_ROOT;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") {
      o.nu = 160, o.nv = 125, o.repeat = 1;
    } else if (a == "--repeat" && i + 1 < argc) {
      o.repeat = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--grid" && i + 2 < argc) {
      o.nu = std::max(3, std::atoi(argv[++i]));
      o.nv = std::max(3, std::atoi(argv[++i]));
    } else if (a == "--data-root" && i + 1 < argc) {
      o.data_root = argv[++i];
    } else {
      usage();
      return false;
    }
  }
  return true;
}

// A torus with slightly jittered vertices (so that zlib sees realistic, not constant, bytes).
msk::io::PolyData torus(int nu, int nv) {
  msk::io::PolyData d;
  d.mesh.vertices.resize(static_cast<Eigen::Index>(nu) * nv, 3);
  d.mesh.triangles.resize(2 * static_cast<Eigen::Index>(nu) * nv, 3);
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> jitter(-1e-4, 1e-4);
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * std::numbers::pi * i / nu, v = 2 * std::numbers::pi * j / nv;
      const double r = 0.1 + 0.03 * std::cos(v) + jitter(rng);
      const int a = i * nv + j, b = ((i + 1) % nu) * nv + j, c = ((i + 1) % nu) * nv + (j + 1) % nv,
                e = i * nv + (j + 1) % nv;
      d.mesh.vertices.row(a) << r * std::cos(u), r * std::sin(u), 0.03 * std::sin(v);
      d.mesh.triangles.row(2 * a) << a, b, c;
      d.mesh.triangles.row(2 * a + 1) << a, c, e;
    }
  return d;
}

// Median wall-clock and process-CPU seconds of `repeat` runs (CPU time shows the cost when
// other processes share the cores).
struct Timing {
  double wall = 0;
  double cpu = 0;
};

Timing median_seconds(int repeat, const std::function<void()>& run) {
  std::vector<double> wall, cpu;
  for (int i = 0; i < repeat; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    run();
    cpu.push_back(static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC);
    wall.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(wall.begin(), wall.end());
  std::sort(cpu.begin(), cpu.end());
  return {wall[wall.size() / 2], cpu[cpu.size() / 2]};
}

void vtp(const Options& o, const std::filesystem::path& dir) {
  const msk::io::PolyData d = torus(o.nu, o.nv);
  for (const bool compress : {false, true}) {
    const char* mode = compress ? "zlib" : "raw";
    const auto path = dir / (std::string("torus_") + mode + ".vtp");
    const msk::io::VtpWriteOptions w{.compress = compress};
    const Timing tw = median_seconds(o.repeat, [&] { msk::io::write_vtp(path, d, w); });
    const auto bytes = static_cast<double>(std::filesystem::file_size(path));
    msk::io::PolyData back;
    const Timing tr = median_seconds(o.repeat, [&] { back = msk::io::read_vtp(path); });
    if (back.mesh.vertices != d.mesh.vertices || back.mesh.triangles != d.mesh.triangles) {
      std::fprintf(stderr, "msk-bench-mesh-io: %s round trip differs\n", mode);
      std::exit(1);
    }
    for (const auto& [metric, t] : {std::pair{"vtp_write_mb_per_s", tw}, std::pair{"vtp_read_mb_per_s", tr}})
      bench::JsonLine()
          .add("bench", "mesh_io")
          .add("metric", metric)
          .add("value", bytes / 1e6 / t.wall)
          .add("unit", "MB/s")
          .add("mode", mode)
          .add("vertices", static_cast<int64_t>(d.mesh.vertex_count()))
          .add("triangles", static_cast<int64_t>(d.mesh.triangle_count()))
          .add("file_bytes", static_cast<int64_t>(bytes))
          .add("seconds", t.wall)
          .add("cpu_seconds", t.cpu)
          .add("cpu_mb_per_s", bytes / 1e6 / t.cpu)
          .add("runs", o.repeat)
          .emit();
  }
}

void lhdl(const Options& o) {
  const auto dir = o.data_root / "lhdl-hip" / "meshes";
  std::vector<std::filesystem::path> files;
  if (std::filesystem::is_directory(dir))
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (e.path().extension() == ".vtk") files.push_back(e.path());
  if (files.empty()) {
    std::fprintf(stderr, "msk-bench-mesh-io: no LHDL meshes under %s; lhdl_load_s skipped\n", dir.c_str());
    return;
  }
  int64_t vertices = 0;
  const Timing t = median_seconds(o.repeat, [&] {
    vertices = 0;
    for (const auto& f : files) vertices += msk::io::read_mesh(f, {.length_unit_m = 0.001}).mesh.vertex_count();
  });
  bench::JsonLine()
      .add("bench", "mesh_io")
      .add("metric", "lhdl_load_s")
      .add("value", t.wall)
      .add("unit", "s")
      .add("cpu_seconds", t.cpu)
      .add("files", static_cast<int64_t>(files.size()))
      .add("vertices", vertices)
      .add("runs", o.repeat)
      .emit();
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parse_args(argc, argv, o)) return 2;
  std::random_device rd;
  const auto dir = std::filesystem::temp_directory_path() / ("msk-bench-mesh-io-" + std::to_string(rd()));
  std::filesystem::create_directories(dir);
  try {
    vtp(o, dir);
    lhdl(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "msk-bench-mesh-io: %s\n", e.what());
    std::filesystem::remove_all(dir);
    return 1;
  }
  std::filesystem::remove_all(dir);
  return 0;
}
