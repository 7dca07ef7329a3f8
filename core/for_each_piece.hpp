// How independent pieces of core's work run: the caller decides, core knows no thread.
#pragma once

#include <cstddef>
#include <functional>

namespace dem2d {

// Runs body(0), ..., body(count - 1): pieces of work that touch disjoint data, so that they may run
// in any order or at once. How is the caller's business (the engine passes its thread team's loop); core knows
// no thread. The default runs them in order.
using ForEachPiece = std::function<void(std::size_t count, const std::function<void(std::size_t)>& body)>;
void inOrder(std::size_t count, const std::function<void(std::size_t)>& body);

// How many pieces of perPiece items cover items (the last one may be short).
inline std::size_t piecesOf(std::size_t items, std::size_t perPiece) { return (items + perPiece - 1) / perPiece; }

}  // namespace dem2d
