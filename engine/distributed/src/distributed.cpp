// Sort-last rendering on MPI (vkvol/distributed.h): each rank's brick, the light scan and the
// compositor.
#include "vkvol/distributed.h"

#include <algorithm>
#include <chrono>
#include <string>

namespace vkvol {
namespace {

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

template <class T>
Result<void> status_of(const Result<T>& r) {
  if (r.ok()) return {};
  return r.error();
}

// A light history's window: texels [x0, x1) × [y0, y1), slices [s0, s1).
struct Window {
  int x0, y0, x1, y1, s0, s1;
  bool empty() const { return x0 >= x1 || y0 >= y1 || s0 >= s1; }
};
Window window_of(const LightHistory& h) {
  return {h.x0, h.y0, h.x0 + h.width, h.y0 + h.height, h.first_slice, h.first_slice + h.layers};
}
Window overlap(const Window& a, const Window& b) {
  return {std::max(a.x0, b.x0), std::max(a.y0, b.y0), std::min(a.x1, b.x1),
          std::min(a.y1, b.y1), std::max(a.s0, b.s0), std::min(a.s1, b.s1)};
}
// An empty history over `w` (0 everywhere): add_history into it copies that part of another.
LightHistory empty_history(const Window& w) {
  LightHistory h{w.x0, w.y0, w.x1 - w.x0, w.y1 - w.y0, w.s0, w.s1 - w.s0, {}};
  h.attenuation.assign(std::size_t(h.width) * std::size_t(h.height) * std::size_t(h.layers), 0.0f);
  return h;
}

// Adds to this rank's light history what every rank whose window overlaps it recorded there
// (vkvol/bricks.h: each texel of a slice is one rank's, 0 in the others, so the sum is exact).
// Windows cover a brick's box seen from the light, so only ranks whose bricks are near in the
// light's view exchange, each the texels both windows hold.
Result<void> add_neighbours_histories(MPI_Comm comm, LightHistory& history, DistributedStats& stats) {
  int rank = 0, size = 0;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  const Window mine = window_of(history);
  std::vector<Window> all(static_cast<std::size_t>(size));
  MPI_Allgather(&mine, 6, MPI_INT, all.data(), 6, MPI_INT, comm);
  std::vector<LightHistory> out(static_cast<std::size_t>(size)), in(static_cast<std::size_t>(size));
  std::vector<MPI_Request> requests;
  for (int r = 0; r < size; ++r) {
    const Window both = overlap(mine, all[std::size_t(r)]);
    if (r == rank || both.empty()) continue;
    LightHistory& send = out[std::size_t(r)] = empty_history(both);
    add_history(send, history);
    LightHistory& receive = in[std::size_t(r)] = empty_history(both);
    const int count = int(send.attenuation.size());
    requests.emplace_back();
    MPI_Isend(send.attenuation.data(), count, MPI_FLOAT, r, 11, comm, &requests.back());
    requests.emplace_back();
    MPI_Irecv(receive.attenuation.data(), count, MPI_FLOAT, r, 11, comm, &requests.back());
    stats.history_bytes_exchanged += 2 * std::uint64_t(count) * sizeof(float);
  }
  if (MPI_Waitall(int(requests.size()), requests.data(), MPI_STATUSES_IGNORE) != MPI_SUCCESS)
    return make_error(ErrorCode::Internal, "the light histories' exchange failed");
  for (const LightHistory& theirs : in)
    if (!theirs.attenuation.empty()) add_history(history, theirs);
  return {};
}

}  // namespace

Result<void> agree_on(MPI_Comm comm, const Result<void>& mine) {
  int rank = 0, size = 0;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  int failed = mine.ok() ? size : rank, first = size;
  MPI_Allreduce(&failed, &first, 1, MPI_INT, MPI_MIN, comm);
  if (first == size) return {};
  std::string message = rank == first ? mine.error().message : std::string();
  int length = int(message.size());
  MPI_Bcast(&length, 1, MPI_INT, first, comm);
  message.resize(std::size_t(length));
  MPI_Bcast(message.data(), length, MPI_CHAR, first, comm);
  int code = rank == first ? int(mine.error().code) : 0;
  MPI_Bcast(&code, 1, MPI_INT, first, comm);
  return make_error(ErrorCode(code), "rank " + std::to_string(first) + ": " + message);
}

Result<Image> render_distributed(Engine& engine, MPI_Comm comm, const BrickGrid& grid, const VolumeView& brick_voxels,
                                 const WholeVolume& whole, const TransferFunction& tf, const Camera& camera,
                                 std::span<const Light> lights, const RenderSettings& settings,
                                 Compositor& compositor, DistributedStats* stats) {
  int rank = 0, size = 0;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  VKVOL_TRY(agree_on(comm, grid.bricks.size() == std::size_t(size)
                            ? Result<void>{}
                            : Result<void>(make_error(ErrorCode::InvalidArgument,
                                                      std::to_string(grid.bricks.size()) + " bricks for " +
                                                          std::to_string(size) + " ranks: one brick per rank"))));
  const Brick& brick = grid.bricks[std::size_t(rank)];
  const std::vector<Box> owned = owned_boxes(grid, whole);
  const BrickFrame frame_of_brick{whole, owned[std::size_t(rank)], {}};
  DistributedStats local;
  local.brick_voxels = brick.stored_voxels();
  VKVOL_TRY(agree_on(comm, engine.set_volume(brick_voxels)));

  // Half-angle, exact at inner faces too (vkvol/bricks.h): the light reaching this brick is the
  // product of the maps of the ranks before it in the light's order (one exclusive scan over a
  // communicator in that order); from it the brick's light history, and the eye passes lit from
  // the sum of every rank's history.
  const bool lit = settings.technique != Technique::ViewAligned;
  RenderSettings s = settings;
  if (lit && s.precision == Precision::Auto) s.precision = Precision::Float32;  // the history is 32f
  // Translucency without its indirect terms is drawn as half-angle slicing (the plan says).
  Technique drawn = settings.technique;
  if (drawn == Technique::Translucent) {
    auto plan = engine.plan(tf, camera, lights, s);
    VKVOL_TRY(agree_on(comm, status_of(plan)));
    drawn = plan->technique;
  }
  BrickFrame frame = frame_of_brick;
  if (drawn == Technique::HalfAngle) {
    auto map = engine.brick_light(tf, camera, lights, s, frame_of_brick, nullptr, &local.brick);
    VKVOL_TRY(agree_on(comm, status_of(map)));
    const auto scan_start = std::chrono::steady_clock::now();
    const std::vector<Light> world_lights = lights_in_world(lights, camera);
    const std::vector<int> order = light_order(grid, owned, world_lights[0]);
    const int position = int(std::find(order.begin(), order.end(), rank) - order.begin());
    MPI_Comm light_comm = MPI_COMM_NULL;
    MPI_Comm_split(comm, 0, position, &light_comm);
    std::vector<float> incoming(map->transmittance.size(), 1.0f);
    MPI_Exscan(map->transmittance.data(), incoming.data(), int(incoming.size()), MPI_FLOAT, MPI_PROD, light_comm);
    if (position == 0) std::fill(incoming.begin(), incoming.end(), 1.0f);  // Exscan leaves the first undefined
    MPI_Comm_free(&light_comm);
    local.light_exchange_ms = ms_since(scan_start);

    BrickFrame from_incoming = frame_of_brick;
    from_incoming.light_in = incoming;
    LightHistory history;
    RenderStats history_stats;
    auto through = engine.brick_light(tf, camera, lights, s, from_incoming, &history, &history_stats);
    VKVOL_TRY(agree_on(comm, status_of(through)));
    local.brick.gpu_ms += history_stats.gpu_ms;
    local.brick.host_ms += history_stats.host_ms;
    const auto sum_start = std::chrono::steady_clock::now();
    VKVOL_TRY(agree_on(comm, add_neighbours_histories(comm, history, local)));
    local.light_exchange_ms += ms_since(sum_start);
    local.history_bytes = history.attenuation.size() * sizeof(float);
    VKVOL_TRY(agree_on(comm, engine.set_light_history(history)));
    frame.light_from_history = true;
  } else if (drawn == Technique::Translucent) {
    // Translucency (vkvol/bricks.h): this rank's light samples, summed with every other rank's
    // (each sample is one rank's and 0 on the others, so the sum is exact), then the brick's frame
    // with the whole light passes from them.
    engine.clear_light_samples();
    LightSamples samples;
    VKVOL_TRY(agree_on(comm, engine.brick_light_samples(tf, camera, lights, s, frame_of_brick, &samples, &local.brick)));
    const auto sum_start = std::chrono::steady_clock::now();
    // In chunks: MPI counts are ints, and a reduction may hold a temporary copy of what it sums.
    constexpr std::size_t kChunk = std::size_t(1) << 24;
    for (std::size_t at = 0; at < samples.coordinates.size(); at += kChunk) {
      const int count = int(std::min(kChunk, samples.coordinates.size() - at));
      MPI_Allreduce(MPI_IN_PLACE, samples.coordinates.data() + at, count, MPI_FLOAT, MPI_SUM, comm);
    }
    local.light_exchange_ms = ms_since(sum_start);
    local.history_bytes = samples.coordinates.size() * sizeof(float);
    local.history_bytes_exchanged = 2 * local.history_bytes;  // at least: all of it in, all of it out
    VKVOL_TRY(agree_on(comm, engine.set_light_samples(samples)));
  }
  RenderStats eye_stats;
  auto eye = engine.render_brick(tf, camera, lights, s, frame, &eye_stats);
  VKVOL_TRY(agree_on(comm, status_of(eye)));
  local.brick.gpu_ms += eye_stats.gpu_ms;
  local.brick.host_ms += eye_stats.host_ms;
  local.brick.slices = eye_stats.slices;
  local.brick.device_bytes = std::max(local.brick.device_bytes, eye_stats.device_bytes);
  local.brick.technique = eye_stats.technique;

  const std::vector<int> front_to_back = eye_order(grid, owned, camera);
  auto composited = compositor.composite(std::move(eye).value(), front_to_back, comm);
  VKVOL_TRY(agree_on(comm, status_of(composited)));
  local.composite = compositor.stats;
  if (stats) *stats = local;
  Image image = std::move(composited).value();
  if (rank == 0) add_background(image, settings.background);
  return image;
}

}  // namespace vkvol
