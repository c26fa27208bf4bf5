#pragma once
//! \file A C++ type as a value: what a runtime-type dispatcher (a switch over an enum of types) hands
//! its generic callback, which takes the type back as `typename decltype(tag)::type`.

namespace core {

template <class T>
struct TypeTag {
  using type = T;
};

}  // namespace core
