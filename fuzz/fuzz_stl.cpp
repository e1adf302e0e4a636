// libFuzzer harness: the stl reader (see targets.hpp).
#include "targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)laserseq::fuzz::run(laserseq::fuzz::Target::kStl,
                            std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
