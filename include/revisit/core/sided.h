// revisit::Inner and revisit::Outer — which side of an unknown true set X a certified set is
// on, as a type (DESIGN.md §2: "a guarantee is read only from an inner set, a forbidden area
// only from an outer one"). Inner<T> holds a set ⊆ X, Outer<T> a set ⊇ X. Both read as the
// plain set (a const reference), but a plain set becomes one only by an explicit constructor —
// the place where a construction's proof ends — and the side-keeping operations
// (geometry/sided_ops.h) are the only other way to make one: inner ∩ inner, inner \ outer,
// erosions of inner sets and dilations of outer ones, translations.
#pragma once

#include <utility>

namespace revisit {

template <class T>
class Outer;

template <class T>
class Inner {
 public:
  Inner() = default;
  /// The caller asserts (and its comment proves) that `set` ⊆ X.
  explicit Inner(T set) : set_(std::move(set)) {}
  /// An outer set is never an inner one (it would read past its conversion to T).
  explicit Inner(const Outer<T>&) = delete;
  const T& get() const { return set_; }
  operator const T&() const { return set_; }  // NOLINT: reading an inner set is always fine
  const T* operator->() const { return &set_; }
  /// The set, moved out (for a container that keeps the side some other way).
  T release() && { return std::move(set_); }

 private:
  T set_{};
};

template <class T>
class Outer {
 public:
  Outer() = default;
  /// The caller asserts (and its comment proves) that `set` ⊇ X.
  explicit Outer(T set) : set_(std::move(set)) {}
  /// An inner set is never an outer one.
  explicit Outer(const Inner<T>&) = delete;
  const T& get() const { return set_; }
  operator const T&() const { return set_; }  // NOLINT: reading an outer set is always fine
  const T* operator->() const { return &set_; }
  T release() && { return std::move(set_); }

 private:
  T set_{};
};

}  // namespace revisit
