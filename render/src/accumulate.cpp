#include "tviv/render/accumulate.hpp"

#include <algorithm>
#include <stdexcept>

namespace tviv::render {

void combine_depth(ImageF& into, const ImageF& piece, Compositing compositing) {
  if (piece.width != into.width || piece.height != into.height)
    throw std::invalid_argument("combine_depth: images differ in size");
  if (compositing == Compositing::maximum) {
    for (std::size_t i = 0; i < into.data.size(); ++i) into.data[i] = std::max(into.data[i], piece.data[i]);
  } else {
    for (std::size_t i = 0; i < into.data.size(); ++i) into.data[i] += piece.data[i];
  }
}

ImageF scaled_depth(const ImageF& depth, double factor) {
  ImageF out = depth;
  if (factor == 1.0) return out;
  for (float& v : out.data) v = static_cast<float>(double(v) * factor);
  return out;
}

DepthAccumulator::DepthAccumulator(int width, int height, Compositing compositing)
    : compositing_(compositing), sum_(width, height) {}

void DepthAccumulator::add(const ImageF& piece) {
  combine_depth(sum_, piece, compositing_);
  ++pieces_;
}

ImageF DepthAccumulator::result(double factor) const { return scaled_depth(sum_, factor); }

}  // namespace tviv::render
