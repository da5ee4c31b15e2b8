// vkvol render --distributed: one process of an MPI job renders one brick (vkvol/distributed.h);
// rank 0 speaks for the job and writes the output.
#include <sys/resource.h>

#include <chrono>
#include <iostream>
#include <string>

#include "exit_status.h"
#include "plan_report.h"
#include "render_command.h"
#include "vkvol/engine.h"
#include "vkvol/image.h"
#ifdef VKVOL_HAVE_MPI
#include "vkvol/distributed.h"
#endif

namespace vkvol::cli {

#ifndef VKVOL_HAVE_MPI

int render_distributed_job(const RenderOptions&) {
  return fail("--distributed: this vkvol was built without MPI (install libopenmpi-dev and rebuild)", kExitUsage);
}

#else

namespace {

// MPI for the life of the command; finalised on every return.
struct MpiSession {
  MpiSession() { MPI_Init(nullptr, nullptr); }
  ~MpiSession() { MPI_Finalize(); }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
};

std::uint64_t peak_rss_bytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return std::uint64_t(usage.ru_maxrss) * 1024;  // kilobytes on Linux
}

}  // namespace

int render_distributed_job(const RenderOptions& given) {
  const auto start = std::chrono::steady_clock::now();
  MpiSession mpi;
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  RenderOptions o = given;
  // Every rank reads the same scene and meets the same errors: rank 0 reports them, once.
  std::streambuf* const stderr_buffer = std::cerr.rdbuf();
  if (rank != 0) {
    o.quiet = true;
    std::cerr.rdbuf(nullptr);
  }
  struct RestoreStderr {
    std::streambuf* buffer;
    ~RestoreStderr() { std::cerr.rdbuf(buffer); }
  } restore{stderr_buffer};

  Scene read;
  if (const auto failed = read_scene(o, "vkvol render", read)) return *failed;
  const std::vector<std::string> outputs =
      o.outputs.empty() ? (read.output.empty() ? std::vector<std::string>{} : std::vector<std::string>{read.output})
                        : o.outputs;
  if (outputs.empty()) return fail("no output file: pass -o OUT.png|OUT.exr (or \"output\" in the scene)", kExitUsage);
  for (const std::string& output : outputs)
    if (auto r = check_output_path(output); !r.ok()) return fail(r.error(), kExitUsage);
  const Technique technique = read.render.technique;
  if (technique != Technique::ViewAligned && technique != Technique::HalfAngle)
    return fail(std::string("--distributed renders view-aligned or half-angle slicing, not ") + to_string(technique),
                kExitUsage);

  LoadedScene loaded;
  if (const auto failed = load_scene_volume(o, read, loaded)) return *failed;
  const Volume& volume = loaded.volume;
  const TransferFunction& tf = loaded.resolved.tf;
  const RenderSettings& settings = loaded.scene.render;
  const glm::ivec3 counts = o.bricks.value_or(brick_counts_for(size, volume.dims()));
  if (counts.x * counts.y * counts.z != size)
    return fail("--bricks " + std::to_string(counts.x) + "," + std::to_string(counts.y) + "," +
                    std::to_string(counts.z) + " makes " + std::to_string(counts.x * counts.y * counts.z) +
                    " bricks for " + std::to_string(size) + " ranks: one brick per rank",
                kExitUsage);
  auto grid = split_volume(volume.dims(), counts, ghost_voxels(tf, settings));
  if (!grid.ok()) return fail(grid.error(), kExitUsage);

  EngineOptions engine_options;
  engine_options.device = o.device;
  engine_options.validate = o.validate;
  auto engine = Engine::create(engine_options);
  Result<void> created = engine.ok() ? Result<void>{} : Result<void>(engine.error());
  if (auto r = agree_on(MPI_COMM_WORLD, created); !r.ok()) return fail(r.error());

  const WholeVolume whole = describe_whole(volume);
  const VolumeView brick_voxels = brick_view(volume, grid->bricks[std::size_t(rank)]);
  std::unique_ptr<Compositor> compositor = make_radix_k_compositor();
  DistributedStats stats;
  auto image = render_distributed(*engine, MPI_COMM_WORLD, *grid, brick_voxels, whole, tf, loaded.resolved.camera,
                                  loaded.scene.lights, settings, *compositor, &stats);
  if (!image.ok()) return fail(image.error());
  if (o.validate) {
    const std::uint64_t mine = engine->validation_message_count();
    std::uint64_t all = 0;
    MPI_Allreduce(&mine, &all, 1, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
    if (all > 0) return fail(std::to_string(all) + " validation message(s) across the ranks; no image written", kExitFailure);
  }

  // What the job cost, the largest over the ranks.
  const std::uint64_t mine[5] = {peak_rss_bytes(), stats.brick.device_bytes,
                                 stats.composite.bytes_sent + stats.composite.bytes_received, stats.history_bytes,
                                 stats.history_bytes_exchanged};
  std::uint64_t most[5] = {0, 0, 0, 0, 0};
  MPI_Reduce(mine, most, 5, MPI_UINT64_T, MPI_MAX, 0, MPI_COMM_WORLD);
  double composite_ms = stats.composite.ms, slowest_composite = 0.0;
  MPI_Reduce(&composite_ms, &slowest_composite, 1, MPI_DOUBLE, MPI_MAX, 0, MPI_COMM_WORLD);
  int written = 1;
  if (rank == 0) {
    const ExrPixelType exr_type = loaded.scene.exr_float ? ExrPixelType::Float : ExrPixelType::Half;
    if (auto r = write_images(outputs, *image, exr_type); !r.ok()) return fail(r.error());
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (!o.quiet)
      std::cerr << "vkvol: rendered " << settings.width << "x" << settings.height << ", " << settings.slices
                << " slices, " << to_string(settings.technique) << " on " << size << " ranks (" << counts.x << "x"
                << counts.y << "x" << counts.z << " bricks) in " << static_cast<long>(ms) << " ms; radix-k "
                << stats.composite.rounds << " round(s), " << static_cast<long>(slowest_composite)
                << " ms, at most " << bytes_text(most[2]) << " exchanged per rank"
                << (most[3] ? "; light history at most " + bytes_text(most[3]) + " a rank, " + bytes_text(most[4]) +
                                  " exchanged"
                            : "")
                << "; peak memory per rank at most " << bytes_text(most[0]) << " (host), " << bytes_text(most[1])
                << " (device)\n";
  }
  MPI_Bcast(&written, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return kExitOk;
}

#endif

}  // namespace vkvol::cli
