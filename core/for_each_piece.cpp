// The default way to run core's pieces of work: one after another.
#include "for_each_piece.hpp"

namespace dem2d {

void inOrder(std::size_t count, const std::function<void(std::size_t)>& body) {
    for (std::size_t k = 0; k < count; ++k) body(k);
}

}  // namespace dem2d
