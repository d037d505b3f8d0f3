#include "postcapture/impact/impact.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "impact/contact.hpp"

namespace postcapture {

namespace {

void check_options(const ImpactOptions& o) {
  if (std::isnan(o.restitution) || o.restitution > 1.0)
    throw std::invalid_argument("ImpactOptions.restitution = " + std::to_string(o.restitution) +
                                " must be in [0, 1] (or < 0 for a plastic capture)");
  if (o.restitution >= 0.0 && (!o.normal.allFinite() || o.normal.norm() < 1e-12))
    throw std::invalid_argument("ImpactOptions.normal has norm " + std::to_string(o.normal.norm()) +
                                ", must be a finite nonzero vector for a restitution impact");
  if (!(o.rank_tolerance > 0.0 && o.rank_tolerance < 1.0))
    throw std::invalid_argument("ImpactOptions.rank_tolerance = " + std::to_string(o.rank_tolerance) +
                                " must be in (0, 1)");
}

// Which components of the 6-vector contact velocity are constrained.
MatX row_selection(const ImpactOptions& o) {
  if (o.restitution >= 0.0) {
    MatX s = MatX::Zero(1, 6);
    s.leftCols<3>() = o.normal.normalized().transpose();
    return s;
  }
  if (o.contact == ContactModel::Point) return MatX::Identity(3, 6);
  return MatX::Identity(6, 6);
}

// Velocity coordinates that take part in the impact: all but the modal rates of a
// side treated as rigid during the impact.
std::vector<int> participating(const Model& m, bool flexible) {
  std::vector<bool> keep(m.nv, true);
  if (!flexible)
    for (const Body& b : m.bodies)
      for (int i = 0; i < b.n_modes; ++i) keep[b.idx_modes_v + i] = false;
  std::vector<int> idx;
  for (int i = 0; i < m.nv; ++i)
    if (keep[i]) idx.push_back(i);
  return idx;
}

}  // namespace

ImpactResult solve_impact(const ImpactBody& chaser, const ImpactBody& payload, const ImpactOptions& options) {
  check_options(options);
  const detail::ContactKinematics k = detail::contact_kinematics(chaser, payload);
  const MatX sel = row_selection(options);
  const MatX ac = sel * k.jc, ap = sel * k.jp;
  const std::vector<int> sc = participating(*chaser.model, options.flexible_chaser);
  const std::vector<int> sp = participating(*payload.model, options.flexible_payload);
  const MatX gc = ac(Eigen::all, sc), gp = ap(Eigen::all, sp);
  const int rows = static_cast<int>(sel.rows());

  ImpactResult r;
  r.constraint_rows = rows;
  MatX g(rows, gc.cols() + gp.cols());
  g << gc, -gp;
  r.jacobian_rank = detail::numerical_rank(g, options.rank_tolerance);
  r.chaser_rank = detail::numerical_rank(gc, options.rank_tolerance);
  r.payload_rank = detail::numerical_rank(gp, options.rank_tolerance);

  // Schur complement of the KKT matrix: the Delassus matrix G M^-1 G^T.
  const Eigen::LLT<MatX> lc(k.mc(sc, sc)), lp(k.mp(sp, sp));
  const MatX xc = lc.solve(gc.transpose()), xp = lp.solve(gp.transpose());
  const MatX delassus = gc * xc + gp * xp;
  const VecX ev = Eigen::SelfAdjointEigenSolver<MatX>(delassus, Eigen::EigenvaluesOnly).eigenvalues();
  r.condition_number = ev.minCoeff() > 0.0 ? ev.maxCoeff() / ev.minCoeff() : INFINITY;
  if (r.jacobian_rank < rows) {
    std::ostringstream os;
    os << "solve_impact: the stacked contact Jacobian [J, -J_p] has rank " << r.jacobian_rank << " < " << rows
       << " constraint rows (chaser J rank " << r.chaser_rank << ", payload J_p rank " << r.payload_rank
       << ", Delassus condition number " << r.condition_number
       << "): the contact impulse is not determined (singular arm configuration or coordinates held by the rigid-impact option)";
    throw std::domain_error(os.str());
  }

  // Required change of the relative contact velocity u = J v - J_p v_p.
  const VecX u = ac * chaser.v - ap * payload.v;
  VecX change = -u;
  if (options.restitution >= 0.0) change = u[0] > 0.0 ? VecX(-(1.0 + options.restitution) * u) : VecX::Zero(1);
  const VecX impulse = delassus.llt().solve(change);

  r.v_chaser = chaser.v;
  r.v_payload = payload.v;
  r.v_chaser(sc) += xc * impulse;
  r.v_payload(sp) -= xp * impulse;
  const Vec6 spatial = sel.transpose() * impulse;
  r.impulse_force = spatial.head<3>();
  r.impulse_moment = spatial.tail<3>();
  detail::fill_kinetic_energies(k, chaser, payload, r);
  return r;
}

bool flexible_impact_model(const std::string& impact_model) {
  if (impact_model == "flexible") return true;
  if (impact_model == "rigid") return false;
  throw std::invalid_argument("impact_model = \"" + impact_model + "\": expected \"flexible\" or \"rigid\"");
}

}  // namespace postcapture
