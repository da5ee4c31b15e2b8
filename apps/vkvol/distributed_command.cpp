// vkvol render --distributed: one process of an MPI job renders one brick (vkvol/distributed.h);
// rank 0 speaks for the job and writes the output.
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <iostream>
#include <string>

#include "exit_status.h"
#include "plan_report.h"
#include "render_command.h"
#include "vkvol/engine.h"
#include "vkvol/histogram.h"
#include "vkvol/image.h"
#include "vkvol/scene.h"
#include "vkvol/volume_io.h"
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
  if (technique == Technique::AxisAligned)
    return fail("--distributed renders view-aligned, half-angle or translucent slicing, not axis-aligned", kExitUsage);

  // Each rank reads only its brick; what the scene needs of the whole volume (value range,
  // histogram, visible box) is reduced over the ranks.
  LoadedScene loaded;
  VolumeView brick_voxels;
  BrickGrid grid;
  WholeVolume whole;
  glm::ivec3 counts(1);
  // The ghost layer before the transfer function is known (it may come from the histogram):
  // as for one with surfaces, which needs the most.
  TransferFunction ghost_tf = read.transfer_function.value_or(TransferFunction{});
  if (read.surface) ghost_tf.surface = *read.surface;
  if (!read.transfer_function) ghost_tf.surface.weight = 1.0;
  LoadOptions load = read.load;
  load.region = [&](glm::ivec3 dims) -> Result<VoxelRegion> {
    counts = o.bricks.value_or(brick_counts_for(size, dims));
    if (counts.x * counts.y * counts.z != size)
      return make_error(ErrorCode::InvalidArgument,
                        "--bricks " + std::to_string(counts.x) + "," + std::to_string(counts.y) + "," +
                            std::to_string(counts.z) + " makes " + std::to_string(counts.x * counts.y * counts.z) +
                            " bricks for " + std::to_string(size) + " ranks: one brick per rank");
    // The spacing is not known yet: the slab reach in voxels is taken for cubic voxels.
    VKVOL_ASSIGN(grid, split_volume(dims, counts, ghost_voxels(ghost_tf, read.render, dims, glm::dvec3(1.0))));
    const Brick& b = grid.bricks[std::size_t(rank)];
    return VoxelRegion{b.stored_first, b.stored_end};
  };
  auto brick = load_volume(read.volume, load);
  if (auto r = agree_on(MPI_COMM_WORLD, brick.ok() ? Result<void>{} : Result<void>(brick.error())); !r.ok())
    return fail(r.error(), r.error().code == ErrorCode::InvalidArgument ? kExitUsage : kExitFailure);
  loaded.volume = std::move(brick).value();
  const Brick& mine = grid.bricks[std::size_t(rank)];
  whole.dims = grid.dims;
  whole.spacing = loaded.volume.spacing();
  whole.origin = loaded.volume.origin() - glm::dvec3(mine.stored_first) * whole.spacing;
  whole.bounds = {whole.origin, whole.origin + glm::dvec3(grid.dims - 1) * whole.spacing};
  const WholeVolume part = describe_whole(loaded.volume);
  MPI_Allreduce(&part.value_min, &whole.value_min, 1, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
  MPI_Allreduce(&part.value_max, &whole.value_max, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  if (!o.quiet) {
    const glm::ivec3 d = loaded.volume.dims();
    std::cerr << "vkvol: loaded " << read.volume << " as " << counts.x << "x" << counts.y << "x" << counts.z
              << " bricks of " << grid.dims.x << "x" << grid.dims.y << "x" << grid.dims.z << ", rank 0's " << d.x
              << "x" << d.y << "x" << d.z << "\n";
  }
  VolumeFacts facts;
  facts.bounds = whole.bounds;
  facts.origin = whole.origin;
  facts.spacing = whole.spacing;
  facts.anatomy = loaded.volume.anatomy;
  // The histogram of the whole volume from every rank's own voxels (ghosts excluded: each voxel
  // counted once), combined pass by pass.
  Histogram histogram;
  if (scene_needs_histogram(read)) {
    Brick own;  // this brick's voxels within its stored ones
    for (int a = 0; a < 3; ++a) {
      const bool last = mine.index[a] + 1 == grid.counts[a];
      own.stored_first[a] = mine.first[a] - mine.stored_first[a];
      own.stored_end[a] = (last ? grid.dims[a] : mine.end[a]) - mine.stored_first[a];
    }
    Histogram::Combine combine;
    combine.doubles = [](std::span<double> v, Histogram::CombineOp op) {
      MPI_Allreduce(MPI_IN_PLACE, v.data(), int(v.size()), MPI_DOUBLE,
                    op == Histogram::CombineOp::Sum ? MPI_SUM : op == Histogram::CombineOp::Min ? MPI_MIN : MPI_MAX,
                    MPI_COMM_WORLD);
    };
    combine.sum_counts = [](std::span<std::uint64_t> v) {
      MPI_Allreduce(MPI_IN_PLACE, v.data(), int(v.size()), MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
    };
    histogram = Histogram::of_parts(brick_view(loaded.volume, own), combine);
    facts.histogram = &histogram;
  }
  // The union of the bricks' visible parts, with the table baked over the whole range: the box
  // one process finds in the whole volume (every visible voxel is in some brick).
  facts.visible_bounds = [&](const TransferFunction& tf) {
    const std::optional<Box> seen = visible_part(loaded.volume, tf, whole.value_min, whole.value_max);
    constexpr double inf = std::numeric_limits<double>::infinity();
    const glm::dvec3 l = seen ? seen->min : glm::dvec3(inf), h = seen ? seen->max : glm::dvec3(-inf);
    const double lo[3] = {l.x, l.y, l.z}, hi[3] = {h.x, h.y, h.z};
    double all_lo[3], all_hi[3];
    MPI_Allreduce(lo, all_lo, 3, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
    MPI_Allreduce(hi, all_hi, 3, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    if (!(all_lo[0] <= all_hi[0])) return whole.bounds;  // nothing visible anywhere
    return Box{{all_lo[0], all_lo[1], all_lo[2]}, {all_hi[0], all_hi[1], all_hi[2]}};
  };
  auto resolved = resolve_scene(read, facts);
  if (!resolved.ok()) return fail(resolved.error());
  loaded.resolved = std::move(resolved).value();
  if (!o.quiet) std::cerr << "vkvol: transfer function: " << loaded.resolved.tf_source << "\n";
  loaded.scene = read;
  loaded.scene.lights = loaded.resolved.lights;
  loaded.scene.render = loaded.resolved.settings;
  brick_voxels = loaded.volume;
  const TransferFunction& tf = loaded.resolved.tf;
  const RenderSettings& settings = loaded.scene.render;

  EngineOptions engine_options;
  engine_options.device = o.device;
  engine_options.validate = o.validate;
  auto engine = Engine::create(engine_options);
  Result<void> created = engine.ok() ? Result<void>{} : Result<void>(engine.error());
  if (auto r = agree_on(MPI_COMM_WORLD, created); !r.ok()) return fail(r.error());

  std::unique_ptr<Compositor> compositor = make_radix_k_compositor();
  DistributedStats stats;
  auto image = render_distributed(*engine, MPI_COMM_WORLD, grid, brick_voxels, whole, tf, loaded.resolved.camera,
                                  loaded.scene.lights, settings, *compositor, &stats);
  if (!image.ok()) return fail(image.error());
  if (o.validate) {
    const std::uint64_t messages = engine->validation_message_count();
    std::uint64_t all = 0;
    MPI_Allreduce(&messages, &all, 1, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
    if (all > 0) return fail(std::to_string(all) + " validation message(s) across the ranks; no image written", kExitFailure);
  }

  // What the job cost, the largest over the ranks.
  const std::uint64_t costs[5] = {peak_rss_bytes(), stats.brick.device_bytes,
                                 stats.composite.bytes_sent + stats.composite.bytes_received, stats.history_bytes,
                                 stats.history_bytes_exchanged};
  std::uint64_t most[5] = {0, 0, 0, 0, 0};
  MPI_Reduce(costs, most, 5, MPI_UINT64_T, MPI_MAX, 0, MPI_COMM_WORLD);
  double composite_ms = stats.composite.ms, slowest_composite = 0.0;
  MPI_Reduce(&composite_ms, &slowest_composite, 1, MPI_DOUBLE, MPI_MAX, 0, MPI_COMM_WORLD);
  // Rank 0 writes; the others wait for it, so no rank leaves while another is in a collective.
  int written = 1;
  Result<void> write;
  if (rank == 0) {
    const ExrPixelType exr_type = loaded.scene.exr_float ? ExrPixelType::Float : ExrPixelType::Half;
    write = write_images(outputs, *image, exr_type);
    written = write.ok() ? 1 : 0;
  }
  MPI_Bcast(&written, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (!written) return rank == 0 ? fail(write.error()) : kExitFailure;
  if (rank == 0) {
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (!o.quiet)
      std::cerr << "vkvol: rendered " << settings.width << "x" << settings.height << ", " << settings.slices
                << " slices, " << to_string(settings.technique) << " on " << size << " ranks (" << counts.x << "x"
                << counts.y << "x" << counts.z << " bricks) in " << static_cast<long>(ms) << " ms; radix-k "
                << stats.composite.rounds << " round(s), " << static_cast<long>(slowest_composite)
                << " ms, at most " << bytes_text(most[2]) << " exchanged per rank"
                << (most[3] ? std::string(stats.brick.technique == Technique::Translucent ? "; light samples"
                                                                                           : "; light history") +
                                  " at most " + bytes_text(most[3]) + " a rank, " + bytes_text(most[4]) + " exchanged"
                            : "")
                << "; peak memory per rank at most " << bytes_text(most[0]) << " (host), " << bytes_text(most[1])
                << " (device)\n";
  }
  return kExitOk;
}

#endif

}  // namespace vkvol::cli
