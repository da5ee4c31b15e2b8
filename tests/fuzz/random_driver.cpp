// A libFuzzer stand-in for compilers without it (the GCC sanitizer build): feeds a fuzz target
// random inputs from a seeded generator, then reports the executions, as libFuzzer's final
// stats do.
//
//   vkvol_fuzz_api [-seconds=N] [-runs=N] [-seed=N] [-max_len=N]
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
  double seconds = 10.0;
  long long runs = -1;
  unsigned seed = 1;
  std::size_t max_len = 512;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* key) { return a.rfind(key, 0) == 0 ? a.c_str() + std::strlen(key) : nullptr; };
    if (const char* s = value("-seconds=")) seconds = std::atof(s);
    else if (const char* r = value("-runs=")) runs = std::atoll(r);
    else if (const char* n = value("-seed=")) seed = unsigned(std::strtoul(n, nullptr, 10));
    else if (const char* m = value("-max_len=")) max_len = std::size_t(std::strtoull(m, nullptr, 10));
    else {
      std::fprintf(stderr, "usage: %s [-seconds=N] [-runs=N] [-seed=N] [-max_len=N]\n", argv[0]);
      return 2;
    }
  }
  std::mt19937_64 rng(seed);
  const auto start = std::chrono::steady_clock::now();
  long long done = 0;
  std::vector<std::uint8_t> input;
  while (runs < 0 ? std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < seconds
                  : done < runs) {
    input.resize(std::size_t(rng() % (max_len + 1)));
    for (auto& b : input) b = std::uint8_t(rng());
    LLVMFuzzerTestOneInput(input.data(), input.size());
    ++done;
  }
  std::printf("stat::number_of_executed_units: %lld\n", done);
  return 0;
}
