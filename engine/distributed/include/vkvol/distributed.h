// vkvol::distributed: sort-last rendering of one volume on many MPI processes, one brick each
// (the rules are vkvol/bricks.h's). Optional: built where MPI is found.
//
//   MPI_Init(&argc, &argv);
//   auto engine = vkvol::Engine::create({});
//   auto image = vkvol::render_distributed(*engine, MPI_COMM_WORLD, volume, counts, tf, camera, lights, settings);
//   // rank 0 holds the image; the others an empty one
#pragma once

#include <mpi.h>

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "vkvol/bricks.h"
#include "vkvol/engine.h"

namespace vkvol {

// Composites the ranks' premultiplied RGBA images (all the same size) front to back with "over".
// `front_to_back[i]` is the rank whose image is i-th from the eye. On return rank 0 holds the
// whole composite (other ranks: an empty image). Collective over `comm`.
class Compositor {
 public:
  virtual ~Compositor() = default;
  virtual Result<Image> composite(Image local, std::span<const int> front_to_back, MPI_Comm comm) = 0;
  // What the last composite moved and how long it took, on this rank.
  struct Stats {
    int rounds = 0;
    std::uint64_t bytes_sent = 0, bytes_received = 0;
    double ms = 0.0;  // the exchange and compositing, not the gather to rank 0
    double gather_ms = 0.0;
  };
  Stats stats;
};

// Radix-k (Peterka et al., SC 2009): the ranks in visibility order form groups of k per round;
// each member takes 1/k of the group's current image region, receives that region from the other
// k − 1 and composites them in order. Rounds follow the prime factors of the rank count, so a
// power of two is binary swap (k = 2 each round) and a prime count is direct send (one round).
// Every rank composites 1/N of the image at the end; rank 0 gathers the pieces.
std::unique_ptr<Compositor> make_radix_k_compositor();

struct DistributedStats {
  RenderStats brick;             // this rank's brick frames
  Compositor::Stats composite;   // this rank's compositing
  // Half-angle: the scan of transmittance maps and the history sum; translucency: the sum of the
  // light samples.
  double light_exchange_ms = 0.0;
  // Half-angle: this rank's light history (its window); translucency: the light samples (the
  // whole light buffer, every slice).
  std::uint64_t history_bytes = 0;
  std::uint64_t history_bytes_exchanged = 0;  // sent and received to sum it with the others'
  std::uint64_t brick_voxels = 0;  // stored by this rank, ghosts included
};

// Every rank learns whether all succeeded: an error on any rank becomes the error of every rank,
// naming the lowest failing rank. Collective, so a rank that failed does not leave the others
// waiting.
Result<void> agree_on(MPI_Comm comm, const Result<void>& mine);

// Renders the volume `whole` describes, split as `grid` (split_volume) with one brick per rank:
// rank r renders grid.bricks[r] from `brick_voxels`, the voxels that brick stores (brick_view of
// a loaded volume, or a sub-extent read: no rank needs the whole volume). Half-angle (at 32f):
// each rank renders its brick's transmittance map; an exclusive product scan over the ranks in
// the light's order gives each the light reaching its brick, from which it records its light
// history; each rank adds the histories of the ranks whose windows overlap its own (bricks near
// in the light's view) and its eye passes read the sum. Translucency (32f): each rank writes its
// brick's light samples, an MPI_Allreduce sums them, and each rank's frame draws the whole light
// passes from the sum.
// Collective; an error on any rank is returned on every rank, naming the rank and its error.
Result<Image> render_distributed(Engine& engine, MPI_Comm comm, const BrickGrid& grid, const VolumeView& brick_voxels,
                                 const WholeVolume& whole, const TransferFunction& tf, const Camera& camera,
                                 std::span<const Light> lights, const RenderSettings& settings,
                                 Compositor& compositor, DistributedStats* stats = nullptr);

}  // namespace vkvol
