// bench/compare_commits: timing of several lpvbox builds in one process: the first (the base, with
// Coordinates::single) and the others (default options) alternate block by block, so that all
// see the same load of the shared box; each ratio is the median over the rounds of its median
// pass over the base's.
#include <dlfcn.h>

#include <libgen.h>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>
struct Side {
  int (*setup)(int, int, int);
  double (*pass)();
};
static Side open_side(const char* path) {
  void* h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    std::fprintf(stderr, "%s\n", dlerror());
    std::exit(1);
  }
  return {reinterpret_cast<int (*)(int, int, int)>(dlsym(h, "shim_setup")),
          reinterpret_cast<double (*)()>(dlsym(h, "shim_pass"))};
}
static double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
int main(int argc, char** argv) {
  if (argc < 7) {
    std::fprintf(stderr, "abn ROUNDS FAMILY CACHED BLOCK BASE.so OTHER.so...\n");
    return 2;
  }
  const int rounds = std::atoi(argv[1]), family = std::atoi(argv[2]), cached = std::atoi(argv[3]),
            block = std::atoi(argv[4]);
  std::vector<Side> sides;
  for (int i = 5; i < argc; ++i) sides.push_back(open_side(argv[i]));
  for (std::size_t s = 0; s < sides.size(); ++s) sides[s].setup(family, cached, s == 0 ? 1 : 0);
  const std::size_t m = sides.size();
  std::vector<std::vector<double>> times(m), ratios(m);
  for (int r = 0; r < rounds; ++r) {
    std::vector<double> med(m);
    for (std::size_t q = 0; q < m; ++q) {
      const std::size_t s = (r % 2 == 0) ? q : m - 1 - q;  // ABC, CBA, ...
      std::vector<double> t(block);
      for (double& v : t) v = sides[s].pass();
      med[s] = median(t);
    }
    for (std::size_t s = 0; s < m; ++s) {
      times[s].push_back(med[s]);
      ratios[s].push_back(med[s] / med[0]);
    }
  }
  std::printf("%d rounds of %d passes, family %d, %s:", rounds, block, family,
              cached ? "cached" : "one-shot");
  for (std::size_t s = 0; s < m; ++s) {
    std::vector<double> q = ratios[s];
    std::sort(q.begin(), q.end());
    std::printf("  [%s] %.3f ms x%.3f (p10 %.3f p90 %.3f)", basename(argv[5 + s]),
                1e3 * median(times[s]), q[q.size() / 2], q[q.size() / 10], q[q.size() * 9 / 10]);
  }
  std::printf("\n");
}
