// Radix-k compositing on MPI (vkvol/distributed.h).
#include <algorithm>
#include <chrono>
#include <cstddef>
#include <numeric>
#include <vector>

#include "vkvol/distributed.h"

namespace vkvol {
namespace {

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

// Pixels [first, first + count) of an image.
struct Span {
  std::size_t first = 0, count = 0;
};
// Piece j of k of `s`, by whole pixels.
Span piece(Span s, int j, int k) {
  const std::size_t a = s.first + s.count * std::size_t(j) / std::size_t(k);
  const std::size_t b = s.first + s.count * std::size_t(j + 1) / std::size_t(k);
  return {a, b - a};
}

std::vector<int> prime_factors(int n) {
  std::vector<int> f;
  for (int p = 2; n > 1;) {
    if (n % p == 0) {
      f.push_back(p);
      n /= p;
    } else {
      ++p;
    }
  }
  return f;
}

class RadixK final : public Compositor {
 public:
  Result<Image> composite(Image local, std::span<const int> front_to_back, MPI_Comm comm) override {
    stats = {};
    const auto start = std::chrono::steady_clock::now();
    int size = 0, rank = 0;
    MPI_Comm_size(comm, &size);
    MPI_Comm_rank(comm, &rank);
    if (int(front_to_back.size()) != size)
      return make_error(ErrorCode::InvalidArgument, "radix-k: the visibility order does not list every rank");
    // Virtual ranks: positions in the visibility order, so every group is a run of consecutive
    // images and compositing it in member order is front to back.
    std::vector<int> virtual_of(static_cast<std::size_t>(size));
    const std::vector<int> rank_of(front_to_back.begin(), front_to_back.end());
    for (int v = 0; v < size; ++v) virtual_of[std::size_t(rank_of[std::size_t(v)])] = v;
    const int me = virtual_of[std::size_t(rank)];

    Span region{0, std::size_t(local.width) * std::size_t(local.height)};
    std::vector<float>& px = local.rgba;
    std::vector<float> incoming;
    int stride = 1;  // virtual-rank distance between group members this round
    for (int k : prime_factors(size)) {
      ++stats.rounds;
      const int digit = (me / stride) % k, base = me - digit * stride;
      // Member j takes piece j; send every other piece to its member, receive mine from all.
      std::vector<MPI_Request> requests;
      const Span mine = piece(region, digit, k);
      incoming.assign(mine.count * 4 * std::size_t(k), 0.0f);
      for (int j = 0; j < k; ++j) {
        if (j == digit) continue;
        const int peer = rank_of[std::size_t(base + j * stride)];
        const Span theirs = piece(region, j, k);
        requests.emplace_back();
        MPI_Isend(px.data() + theirs.first * 4, int(theirs.count * 4), MPI_FLOAT, peer, 7, comm, &requests.back());
        stats.bytes_sent += theirs.count * 4 * sizeof(float);
        requests.emplace_back();
        MPI_Irecv(incoming.data() + mine.count * 4 * std::size_t(j), int(mine.count * 4), MPI_FLOAT, peer, 7, comm,
                  &requests.back());
        stats.bytes_received += mine.count * 4 * sizeof(float);
      }
      std::copy_n(px.data() + mine.first * 4, mine.count * 4, incoming.data() + mine.count * 4 * std::size_t(digit));
      if (int rc = MPI_Waitall(int(requests.size()), requests.data(), MPI_STATUSES_IGNORE); rc != MPI_SUCCESS)
        return make_error(ErrorCode::Internal, "radix-k: an exchange failed");
      // Front to back: the accumulated image over the next member's.
      float* out = px.data() + mine.first * 4;
      std::copy_n(incoming.data(), mine.count * 4, out);
      for (int j = 1; j < k; ++j) {
        const float* back = incoming.data() + mine.count * 4 * std::size_t(j);
        for (std::size_t i = 0; i < mine.count * 4; i += 4) {
          const float t = 1.0f - out[i + 3];
          for (std::size_t c = 0; c < 4; ++c) out[i + c] += t * back[i + c];
        }
      }
      region = mine;
      stride *= k;
    }
    stats.ms = ms_since(start);

    // Rank 0 gathers every rank's final region (each knows them all: the same splits).
    const auto gather_start = std::chrono::steady_clock::now();
    std::vector<int> counts(static_cast<std::size_t>(size)), displs(static_cast<std::size_t>(size));
    for (int r = 0; r < size; ++r) {
      Span s{0, std::size_t(local.width) * std::size_t(local.height)};
      int st = 1;
      const int v = virtual_of[std::size_t(r)];
      for (int k : prime_factors(size)) {
        s = piece(s, (v / st) % k, k);
        st *= k;
      }
      counts[std::size_t(r)] = int(s.count * 4);
      displs[std::size_t(r)] = int(s.first * 4);
    }
    Image result;
    if (rank == 0) result = Image(local.width, local.height);
    MPI_Gatherv(px.data() + region.first * 4, int(region.count * 4), MPI_FLOAT, rank == 0 ? result.rgba.data() : nullptr,
                counts.data(), displs.data(), MPI_FLOAT, 0, comm);
    if (rank != 0) stats.bytes_sent += region.count * 4 * sizeof(float);
    stats.gather_ms = ms_since(gather_start);
    return result;
  }
};

}  // namespace

std::unique_ptr<Compositor> make_radix_k_compositor() { return std::make_unique<RadixK>(); }

}  // namespace vkvol
