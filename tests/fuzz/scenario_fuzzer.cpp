// libFuzzer harness of the scenario reader: any input must give a Scenario or a
// std::invalid_argument naming the file, never a crash, a hang or another
// exception. Built by `make libfuzz` (clang with AddressSanitizer and
// UndefinedBehaviorSanitizer), seeded with the shipped scenarios.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "postcapture/io/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    postcapture::parse_scenario(text, "fuzz.toml");
  } catch (const std::invalid_argument& e) {
    if (std::string(e.what()).rfind("fuzz.toml:", 0) != 0) std::abort();  // every rejection names file:line
  }
  return 0;
}
