#pragma once
// What the rings and the triple buffers carry: values the RT side can copy without the heap.
//
// The test is "trivially destructible and copy-assignable", not "trivially copyable": a type that
// owns heap memory has to free it in a destructor, so std::vector, std::string, std::function and
// Eigen's dynamic matrices are rejected, while Eigen's fixed-size matrices, which the signal frame
// and the model are made of, are accepted (Eigen declares their copy operations itself, so they
// are not trivially copyable, but they copy plain arrays of doubles and cannot allocate).

#include <type_traits>

namespace mpos::rt {

template <typename T>
concept FixedSizeValue = std::is_trivially_destructible_v<T> && std::is_copy_assignable_v<T> &&
    std::is_copy_constructible_v<T>;

}  // namespace mpos::rt
