#pragma once
// Frequency-domain analysis of a frozen single-loop system (pure Eigen; no SUNDIALS, no HDF5): the
// loop transfer L(jw) = C (jw I - A)^-1 B + D of a state-space model broken at one signal, by a
// complex LU solve at each frequency (never an explicit inverse), a frequency grid dense near the
// modal frequencies, and the gain and phase margins at every crossing, located exactly (bisection
// on L itself, not on the grid). Convention: negative feedback, the closed loop is stable-equivalent
// to 1 + L(s) = 0; a phase crossover is arg L = -180 deg (L real negative), a gain crossover |L| = 1.
#include <Eigen/Dense>
#include <complex>
#include <string>
#include <vector>

#include "lvsim/model/filters.hpp"  // StateSpace (SISO: A, B, C, D)

namespace lvsim {

// Throws std::invalid_argument on inconsistent sizes; std::domain_error if jw is an eigenvalue of A.
std::complex<double> loopResponse(const StateSpace& s, double w);

// Log grid from w_min to w_max (rad/s) with `per_decade` points per decade, plus `dense` points
// spread over [w (1 - rel), w (1 + rel)] around each modal frequency inside the range; sorted,
// unique. Throws std::invalid_argument on an empty range (w_min <= 0, w_max <= w_min, per_decade < 1).
std::vector<double> frequencyGrid(double w_min, double w_max, int per_decade, const std::vector<double>& modal_w,
                                  double rel = 0.05, int dense = 41);

enum class CrossingKind { Gain, Phase };

struct Crossing {
  CrossingKind kind = CrossingKind::Gain;
  double w = 0;          // rad/s (0: the static phase crossover, L(0) real negative)
  double margin = 0;     // Gain crossing: phase margin 180 + arg L in deg, in (-180, 180];
                         // Phase crossing: gain margin -20 log10 |L| in dB
};

// Every crossing between consecutive grid frequencies (and at w = 0 if the grid starts there and A
// is nonsingular), in increasing w. Throws std::invalid_argument on a grid with < 2 points.
std::vector<Crossing> stabilityMargins(const StateSpace& s, const std::vector<double>& grid);

// One eigenvalue of a frozen system, identified by its eigenvectors: `group` is the state group with
// the largest share of the mode's participation factors |p_ki| = |w_ik v_ki| (v_i the right, w_i the
// left eigenvector, W = V^-1; Perez-Arriaga, Verghese & Schweppe 1982): unlike a share of |v|^2 they
// do not depend on the states' units (a diagonal scaling cancels in w_ik v_ki). `share` is that
// group's fraction of sum_k |p_ki| (in (0, 1]).
struct Eigenmode {
  std::complex<double> lambda;
  int group = 0;
  double share = 0;
  double omega() const { return std::abs(lambda); }                                     // rad/s
  double zeta() const { return omega() > 0 ? -lambda.real() / omega() : std::nan(""); }  // 1 (NaN at lambda = 0)
};

// The eigen-decomposition A = V diag(lambda) W with W = V^-1 (its rows are the left eigenvectors,
// normalized so that w_k v_k = 1), and the participation factors p_ik = |W(k, i) V(i, k)| of
// state i in mode k (column k of `participation`, not normalized).
struct EigenDecomposition {
  Eigen::VectorXcd lambda;
  Eigen::MatrixXcd V, W;
  Eigen::MatrixXd participation;
};
EigenDecomposition eigenDecompose(const Eigen::MatrixXd& A);

// The mode of each eigenvalue of `d` in its order (identifyModes without the sort).
std::vector<Eigenmode> modesOf(const EigenDecomposition& d, const std::vector<int>& group_of_state, int n_groups);

// Every eigenvalue of A with its group (group_of_state[k] in [0, n_groups) for each state k),
// sorted by group, then |lambda|, then decreasing Im. Throws std::invalid_argument on a size mismatch.
std::vector<Eigenmode> identifyModes(const Eigen::MatrixXd& A, const std::vector<int>& group_of_state, int n_groups);

}  // namespace lvsim
