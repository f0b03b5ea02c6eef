#pragma once
// Depth images accumulated piece by piece: a long series is drawn one step pair at a time (each
// pair extracted, projected, drawn and dropped), and the pairs' depth images (image.hpp) combine
// into the image of the whole volume. Both compositing modes allow it: additive compositing sums
// optical depths, maximum compositing takes the per-channel maximum, and both are
// order-independent up to float rounding. The pieces are combined in call order (pair order), so
// the result is the same at any thread count.
//
// Linear in tau: a depth image is tau times the image drawn with tau = 1 (and max(tau x) =
// tau max(x) for tau > 0), so a stream whose tau is only known at its end (the "auto" rule,
// auto_tau.hpp, estimated over the same pass) draws with tau = 1 and scales once at the end.
#include "tviv/render/draw_list.hpp"
#include "tviv/render/image.hpp"

namespace tviv::render {

// Combines `piece` into `into` as `compositing` does: a sum, or the per-channel maximum.
void combine_depth(ImageF& into, const ImageF& piece, Compositing compositing);

// Every channel times `factor` (one rounding per value: the product is formed in double).
ImageF scaled_depth(const ImageF& depth, double factor);

class DepthAccumulator {
 public:
  DepthAccumulator(int width, int height, Compositing compositing = Compositing::additive);
  // Adds one piece (a depth image of the same size).
  void add(const ImageF& piece);
  std::size_t pieces() const { return pieces_; }
  Compositing compositing() const { return compositing_; }
  // The accumulated image times `factor` (1: as drawn). Zero everywhere when nothing was added.
  ImageF result(double factor = 1.0) const;

 private:
  Compositing compositing_;
  ImageF sum_;
  std::size_t pieces_ = 0;
};

}  // namespace tviv::render
