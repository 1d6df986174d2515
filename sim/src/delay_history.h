#pragma once
// The history of the delayed input (simulator.h, "Method"): the grid nodes (u_j, u̇_j) =
// (K x_j, K ẋ_j) in a ring, the nodes at derivative breakpoints jτ between them, and the cubic
// Hermite interpolant that gives u(θ) anywhere in between. Storing u = K x (m numbers per node)
// instead of x (n numbers) is cheaper and gives the same interpolant, which is linear.

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Dense>

namespace tausynth::sim::internal {

/// Weights of the cubic Hermite interpolant at θ ∈ [0, 1] of an interval of length h:
/// p(θ) = w0 p0 + w1 p0' + w2 p1 + w3 p1'.
inline void HermiteWeights(double th, double h, double w[4]) {
  const double t2 = th * th, t3 = t2 * th;
  w[0] = 2 * t3 - 3 * t2 + 1;     // p0
  w[1] = (t3 - 2 * t2 + th) * h;  // h m0
  w[2] = -2 * t3 + 3 * t2;        // p1
  w[3] = (t3 - t2) * h;           // h m1
}

template <int M>
class DelayHistory {
 public:
  using UVec = Eigen::Matrix<double, M, 1>;
  using RingMat = Eigen::Matrix<double, M, Eigen::Dynamic>;

  /// The current step's tentative polynomial on [ta, tb]: known start (ua, dua), tentative end
  /// (ub, dub). Used when the delayed point lies beyond the last known node (τ < dt).
  struct Segment {
    double ta, tb;
    UVec ua, dua, ub, dub;
  };

  /// The Hermite interpolant through (ta, ua, dua) and (tb, ub, dub) at t.
  static void Hermite(double ta, const UVec& ua, const UVec& dua, double tb, const UVec& ub,
                      const UVec& dub, double t, UVec& out) {
    double w[4];
    const double h = tb - ta;
    HermiteWeights((t - ta) / h, h, w);
    out = w[0] * ua + w[1] * dua + w[2] * ub + w[3] * dub;
  }

  /// m inputs, step dt, a delay of `whole_steps` steps: the lookups reach back at most
  /// whole_steps + 3 nodes, so the ring holds a power of two >= whole_steps + 8. All zero.
  void Reset(int m, long whole_steps, double dt_s) {
    dt_ = dt_s;
    long cap = 8;
    while (cap < whole_steps + 8) cap <<= 1;
    mask_ = cap - 1;
    ringU_ = RingMat::Zero(m, cap);
    ringDU_ = RingMat::Zero(m, cap);
    last_grid_ = 0;
    bp_nodes_.clear();
  }

  /// u and u̇ at grid node j (a ring column, writable).
  auto U(long j) { return ringU_.col(j & mask_); }
  auto DU(long j) { return ringDU_.col(j & mask_); }

  /// The Hermite interpolant on grid interval [t_j, t_{j+1}] with precomputed weights w.
  void Interpolate(long j, const double w[4], UVec& out) const {
    const long a0 = j & mask_, a1 = (j + 1) & mask_;
    out = w[0] * ringU_.col(a0) + w[1] * ringDU_.col(a0) + w[2] * ringU_.col(a1) + w[3] * ringDU_.col(a1);
  }

  /// Stores grid node j, the last known one.
  void SetGridNode(long j, const UVec& u, const UVec& du) {
    ringU_.col(j & mask_) = u;
    ringDU_.col(j & mask_) = du;
    last_grid_ = j;
  }
  void set_last_grid(long j) { last_grid_ = j; }

  /// A node at breakpoint t (between grid nodes, after every earlier one).
  void AddBreakpointNode(double t, const UVec& u, const UVec& du) { bp_nodes_.push_back(Node{t, u, du}); }

  /// u(θ) from the history (zero for θ <= 0), from the current step's tentative polynomial when
  /// θ lies beyond the last known node. Always inlined: it is the inner loop of the τ < dt path,
  /// and shared by every state size n, so the compiler would otherwise keep one out-of-line copy.
  EIGEN_ALWAYS_INLINE void Lookup(double th, const Segment* tent, UVec& out) const {
    if (th <= 0.0) {
      out.setZero();
      return;
    }
    if (tent && th > tent->ta) {
      Hermite(tent->ta, tent->ua, tent->dua, tent->tb, tent->ub, tent->dub, th, out);
      return;
    }
    const double t_last = static_cast<double>(last_grid_) * dt_;
    // Known nodes bracketing θ: grid nodes, with any breakpoint nodes between them.
    double tl, tr;
    UVec const *ul, *dul, *ur = nullptr, *dur = nullptr;
    long j;
    if (th > t_last) {
      j = last_grid_;
    } else {
      j = std::clamp(static_cast<long>(std::floor(th / dt_)), 0L, std::max(0L, last_grid_ - 1));
    }
    tl = static_cast<double>(j) * dt_;
    gl_u_ = ringU_.col(j & mask_);
    gl_du_ = ringDU_.col(j & mask_);
    ul = &gl_u_;
    dul = &gl_du_;
    const double tj1 = tl + dt_;
    tr = tj1;
    for (const Node& b : bp_nodes_) {
      if (b.t <= tl || b.t >= tj1) continue;
      if (b.t < th) {
        tl = b.t;
        ul = &b.u;
        dul = &b.du;
      } else {
        tr = b.t;
        ur = &b.u;
        dur = &b.du;
        break;
      }
    }
    if (!ur) {
      if (j + 1 > last_grid_) {
        // θ at (or a rounding error beyond) the last known node.
        out = *ul + (th - tl) * *dul;
        return;
      }
      gr_u_ = ringU_.col((j + 1) & mask_);
      gr_du_ = ringDU_.col((j + 1) & mask_);
      ur = &gr_u_;
      dur = &gr_du_;
      tr = tj1;
    }
    Hermite(tl, *ul, *dul, tr, *ur, *dur, th, out);
  }

 private:
  struct Node {
    double t;
    UVec u, du;
  };

  double dt_ = 0.0;
  long mask_ = 0, last_grid_ = 0;
  RingMat ringU_, ringDU_;
  std::vector<Node> bp_nodes_;
  mutable UVec gl_u_, gl_du_, gr_u_, gr_du_;  // scratch of Lookup
};

}  // namespace tausynth::sim::internal
