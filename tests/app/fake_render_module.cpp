// Render modules that the loader must refuse (tests/app/render_module_test.sh): built three times,
// with FAKE_MODULE set to
//   1  an entry point reporting interface version 999;
//   2  interface version 1 but another build ("ptnsb 0.0.0 (fake)");
//   3  no entry point at all.
// Self-contained on purpose: only the table's first three fields, which every interface version
// keeps (render/render_module.hpp), so that it stays a fake whatever the real table becomes.
#include <cstdint>

namespace {

struct TableHead {
  std::uint32_t abi_version;
  std::uint32_t size;
  const char* build;
  void* functions[16];  // never called: the loader stops at the version or the build
};

}  // namespace

#if FAKE_MODULE == 1 || FAKE_MODULE == 2
extern "C" __attribute__((visibility("default"))) const TableHead* ptnsb_render_module_v1() {
  static const TableHead table = {
      FAKE_MODULE == 1 ? 999u : 1u, sizeof(TableHead), "ptnsb 0.0.0 (fake)", {}};
  return &table;
}
#else
extern "C" __attribute__((visibility("default"))) int ptnsb_not_a_render_module() {
  return 0;
}
#endif
