// The ordinary suite's driver of a fuzz target: every file of the folders (or the files) named on the
// command line through LLVMFuzzerTestOneInput, as libFuzzer would call it. A crash, a sanitizer report or an
// escaping exception fails the test, as it fails a fuzzing run; an empty folder is an error (no corpus, no
// test), and so is a peak memory past libFuzzer's limit of CI (2048 MiB). Prints how many inputs ran.
#include <sys/resource.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  std::vector<fs::path> inputs;
  for (int a = 1; a < argc; ++a) {
    if (fs::is_directory(argv[a])) {
      for (const fs::directory_entry& e : fs::directory_iterator(argv[a]))
        if (e.is_regular_file()) inputs.push_back(e.path());
    } else {
      inputs.push_back(argv[a]);
    }
  }
  if (inputs.empty()) {
    std::fprintf(stderr, "no inputs: give corpus folders or files\n");
    return 2;
  }
  for (const fs::path& p : inputs) {
    std::ifstream in(p, std::ios::binary);
    if (!in) {
      std::fprintf(stderr, "cannot read %s\n", p.c_str());
      return 2;
    }
    const std::vector<char> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  }
  // libFuzzer's -rss_limit_mb=2048, as CI runs the targets: an input that needs more is a bug (a size not
  // checked before allocating), here too.
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  if (usage.ru_maxrss > 2048L * 1024) {
    std::fprintf(stderr, "peak memory %ld MiB, past the 2048 MiB a fuzz target may use\n", usage.ru_maxrss / 1024);
    return 1;
  }
  std::printf("%zu inputs ran, peak memory %ld MiB\n", inputs.size(), usage.ru_maxrss / 1024);
  return 0;
}
