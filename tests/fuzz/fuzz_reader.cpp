// libFuzzer target for one mesh reader, chosen at compile time (RAYCONTACT_FUZZ_FORMAT = stl,
// obj or vtp): any input must either parse into a mesh (which is then diagnosed) or raise
// raycontact::Error; anything else (a crash, a sanitizer report, another exception, a hang) is a
// finding. Seed corpora: tests/fuzz/corpus/<format>/; fixed findings: tests/fuzz/regressions/.
#include <cstddef>
#include <cstdint>
#include <string>

#include <raycontact/mesh/diagnostics.hpp>
#include <raycontact/mesh/obj.hpp>
#include <raycontact/mesh/stl.hpp>
#include <raycontact/mesh/vtp.hpp>

#define RAYCONTACT_CAT2(a, b) a##b
#define RAYCONTACT_CAT(a, b) RAYCONTACT_CAT2(a, b)

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    const raycontact::TriangleMesh<double> m =
        raycontact::RAYCONTACT_CAT(parse_, RAYCONTACT_FUZZ_FORMAT)<double>(bytes, "fuzz");
    (void)raycontact::diagnose(m);
  } catch (const raycontact::Error&) {
  }
  return 0;
}
