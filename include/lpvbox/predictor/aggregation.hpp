#pragma once
/// @file
/// The choice of bound for the vertex term of the polytopic predictor.

namespace lpvbox {

/// How the novel predictor bounds the vertex term \f$\sum_i \lambda_i \Delta A_i x\f$
/// (docs/soundness.md). All three are sound; each is never looser than the one before.
enum class Aggregation {
  sum,         ///< the paper's \f$\Delta A_+\overline{x}^+ + \Delta A_-\underline{x}^-\f$,
               ///< \f$\Delta A_\pm = \sum_i \Delta A_i^\pm\f$
  max,         ///< \f$\max_i (\Delta A_i^+\overline{x}^+ + \Delta A_i^-\underline{x}^-)\f$
               ///< elementwise, since \f$\sum_i \lambda_i = 1\f$
  max_lemma1,  ///< \f$\max_i (\Delta A_i^+\overline{x} - \Delta A_i^-\underline{x})\f$,
               ///< Lemma 1 per vertex: the exact bound of each vertex over the box
};

}  // namespace lpvbox
