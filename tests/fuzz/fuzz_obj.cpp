// libFuzzer target for the OBJ reader: any input must either parse into a mesh (which is then
// diagnosed) or raise raycontact::Error; anything else (a crash, a sanitizer report, another
// exception, a hang) is a finding. Seed corpus: tests/fuzz/corpus/obj/.
#include <cstddef>
#include <cstdint>
#include <string>

#include <raycontact/mesh/diagnostics.hpp>
#include <raycontact/mesh/obj.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    const raycontact::TriangleMesh<double> m = raycontact::parse_obj<double>(bytes, "fuzz.obj");
    (void)raycontact::diagnose(m);
  } catch (const raycontact::Error&) {
  }
  return 0;
}
