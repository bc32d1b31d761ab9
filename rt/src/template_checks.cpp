// The ring and the triple buffer are header-only templates. Instantiating every member here once
// compiles them with the project's warnings and puts them in front of clang-tidy, which only
// reads translation units.

#include <cstdint>

#include "mpos/rt/spsc_ring.hpp"
#include "mpos/rt/triple_buffer.hpp"

namespace mpos::rt {

namespace {
struct CheckedModel {
  double values[8];
  std::uint32_t mask;
};
}  // namespace

template class SpscRing<std::uint64_t>;
template class TripleBuffer<CheckedModel>;

}  // namespace mpos::rt
