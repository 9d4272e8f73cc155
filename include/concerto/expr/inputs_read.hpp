// The input slots a type reads, found at compile time from its declared Operands down to
// the expr::Input leaves: what the controller checks against the sensors it provides.
#pragma once

#include "concerto/expr/expression.hpp"
#include "concerto/expr/signals.hpp"

namespace concerto::expr {

// Doubles [kOffset, kOffset + kWidth) of the context's inputs.
template <int kOffset, int kWidth>
struct InputSlot {
  static constexpr int offset = kOffset;
  static constexpr int width = kWidth;
};
template <class... S>
struct InputSlots {};

template <class T>
concept DeclaresOperands = requires { typename T::Operands; };

namespace detail {

template <class... L>
struct ConcatSlots;
template <>
struct ConcatSlots<> {
  using type = InputSlots<>;
};
template <class... A>
struct ConcatSlots<InputSlots<A...>> {
  using type = InputSlots<A...>;
};
template <class... A, class... B, class... Rest>
struct ConcatSlots<InputSlots<A...>, InputSlots<B...>, Rest...> {
  using type = typename ConcatSlots<InputSlots<A..., B...>, Rest...>::type;
};

template <class T>
struct InputsReadOf;
template <class List>
struct InputsReadOfList;
template <class... T>
struct InputsReadOfList<Operands<T...>> {
  using type = typename ConcatSlots<typename InputsReadOf<T>::type...>::type;
};

template <class T, bool = DeclaresOperands<T>>
struct OperandInputs {
  using type = typename InputsReadOfList<typename T::Operands>::type;
};
template <class T>
struct OperandInputs<T, false> {  // the assertion below has said why: no further errors
  using type = InputSlots<>;
};

template <class T>
struct InputsReadOf {
  static_assert(DeclaresOperands<T>,
                "concerto: a skill, a constraint, a monitor and an expression node declare what they evaluate as "
                "`using Operands = expr::Operands<...>;` (expr::Operands<> for none), so that the input slots a skill "
                "reads can be checked against the sensors the controller provides");
  using type = typename OperandInputs<T>::type;
};
template <class K, int kOffset>
struct InputsReadOf<Slot<K, kOffset, SlotSource::kInput>> {
  using type = InputSlots<InputSlot<kOffset, kSlotWidth<K>>>;
};

}  // namespace detail

// Every input slot T reads (an InputSlots<InputSlot<offset, width>...>, a slot once per
// leaf that reads it), through T::Operands recursively; a type in the tree that declares
// no Operands does not compile, with the rule in the message. Compile time only.
template <class T>
using InputsRead = typename detail::InputsReadOf<T>::type;

}  // namespace concerto::expr
