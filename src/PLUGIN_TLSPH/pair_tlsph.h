/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: pair_style tlsph
   Total-Lagrangian SPH solid: kernel-corrected deformation gradient, unrotated
   constitutive update, PK1 forces over reference partners (Manson 2019, 2.1.1-2.1.4).
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
#else

#ifndef LMP_PAIR_TLSPH_H
#define LMP_PAIR_TLSPH_H

#include "pair.h"
#include "tlsph_kernel.h"
#include "tlsph_material.h"

#include <utility>
#include <vector>

namespace LAMMPS_NS {

class FixTLSPHState;

class PairTLSPH : public Pair {
 public:
  PairTLSPH(class LAMMPS *);
  ~PairTLSPH() override;
  // the pair tlsph of this LAMMPS instance, or nullptr; with a style name, an error naming
  // that style instead of nullptr (how the other TLSPH styles reach the pair)
  static PairTLSPH *find(class LAMMPS *, const char *required_by = nullptr);
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  void init_list(int, class NeighList *) override;
  double init_one(int, int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_restart_settings(FILE *) override;
  void read_restart_settings(FILE *) override;
  double memory_usage() override;

  // energy tallies (FixTLSPHState::Tally), kept every step once compute tlsph/energy asks
  void request_tally() { tally_requested = 1; }
  double stable_dt() const { return dt_crit; }    // this rank's CFL limit l/(c + |v|)
  double damping_dt() const { return dt_damp; }   // this rank's limit of the damping forces
  void request_damping_dt() { damping_requested = true; }    // measured only when asked
  bool has_damping() const;    // some type has viscosity or hourglass control
  FixTLSPHState *state;

  // reference resets (driven by fix tlsph/reset)
  void set_reset_trigger(double up, double length);    // 0 0: no trigger measurement
  // per particle: max_j |x_ij - X_ij| / threshold, last step
  double trip_ratio(int i) const { return tripratio[i]; }
  int body_of(int i) const;    // molecule ID when bodies are molecules, else 0
  bool molecule_bodies() const { return bodies_by_molecule; }
  // per-particle fields now, evaluated when an output asks (the step itself stores none)
  bool deformation(int i, TLSPH::Mat3 &F) const;    // F of particle i now (Eq. 8); det F > 0
  TLSPH::Mat3 cauchy_stress(int i, const TLSPH::Mat3 &F) const;    // Eq. 19
  double pressure(int i, double J) const;    // EOS pressure at det F = J since the reset
  double hourglass_error(int i, const TLSPH::Mat3 &F) const;       // Eq. 16-17
  // weights of the linear extrapolation of particle i's partners to the point at reference
  // offset d from i: x_i + F_i d = sum_k w_k x_k, k = i (first entry) and its partners
  void extrapolation_weights(int i, const TLSPH::Vec3 &d,
                             std::vector<std::pair<int, double>> &w) const;
  void build_partners(const std::vector<char> *only = nullptr);    // Eq. 6-7
  // SPH volume fraction at i, sum_j V_j W(|x_ij|, h_i) over i and the TLSPH particles in
  // its neighbour list, with V_j = vol[j * stride] and h_i = skr V_i^(1/dim) (so that a
  // homogeneous compression leaves it unchanged)
  double volume_fraction(int i, const int *jlist, int jnum, const double *vol, int stride) const;
  // the same sum with reference volumes, and the sum for the neighbourhood moved affinely
  // by F since the last reset (the volume consistency of pair_coeff consistency; needs
  // forward_reference() and the ghosts' V0 first); with Q, also dphi_aff/dF contracted
  bool consistency_sums(int i, const TLSPH::Mat3 &F, const int *jlist, int jnum, double &phi,
                        double &phi_aff, TLSPH::Mat3 *Q) const;
  // the same with the reference volumes V0_j = v0[j * stride] and i's support radius h;
  // without phi only the affine sum
  bool consistency_sums(int i, const TLSPH::Mat3 &F, const int *jlist, int jnum,
                        const double *v0, int stride, double h, double *phi, double &phi_aff,
                        TLSPH::Mat3 *Q) const;
  void forward_reference();    // reference positions X0 of local and ghost atoms
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;

 protected:
  double *tripratio;
  bool bodies_by_molecule;
  TLSPH::Kernel kernel;
  std::vector<TLSPH::Material> mat;    // per type, 1-based
  int restart_version = 0;             // layout of the restart file being read
  std::string restart_state_id;        // its state fix's ID (empty: none or not built)
  class NeighList *list_build;         // occasional full list used to build partners
  int tally_requested;
  bool seed_hg;    // this force computation built the partners (no last hourglass force)
  std::vector<double> hgforce;    // hourglass force on local and ghost atoms, this step (3)
  double dt_crit, dt_damp;
  bool damping_requested;    // a CFL-adaptive integrator uses damping_dt (reset at init)
  int maxwarn;
  double cut_factor;                  // ghost cutoff / support radius
  std::vector<double> hmax_type;      // largest support radius per type

  enum { VISC = 1, HG = 2, OUT = 4, TRIP = 8, FAIL = 16 };    // effects a step evaluates
  template <int FL> void eval(const std::vector<char> &these);    // the particles of these types
  // the stages of eval, per particle
  struct Kinematics {    // Eq. 8-9
    TLSPH::Mat3 F, Fd;
    double trip2;        // largest squared change of a bond's separation since the reset
  };
  struct Constitutive {    // Eq. 10-11, 19-25
    TLSPH::Mat3 R, L, s, A;    // rotation, velocity gradient, unrotated deviator, V P
    double J, e;               // det F, stored elastic energy (where an output asks)
    double stretch;            // the CFL length's stretch, sqrt(3 / tr C^-1), at most 1
  };
  struct Bonds {    // what the velocity-dependent effects need of the bonds of the particle in hand
    std::vector<TLSPH::Vec3> sep, rel;    // x_j - x_i, v_j - v_i
    std::vector<double> r2, vr, mj;       // |x_ij|^2, v_ij . x_ij, the partner's mass
    std::vector<double> visc, rate;       // the viscosity's factor along x_ij, its damping rate
    void resize(int n)
    {
      for (auto *v : {&sep, &rel}) v->resize(n);
      for (auto *v : {&r2, &vr, &mj, &visc, &rate}) v->resize(n);
    }
  };
  template <int FL>
  void kinematics(int i, Kinematics &, Bonds &, std::vector<int> &gone) const;
  template <int FL> bool constitutive(int i, const Kinematics &, bool advance, Constitutive &);
  template <int FL>
  void bond_forces(int i, const Kinematics &, const Constitutive &, Bonds &, bool advance,
                   TLSPH::Mat3 &damp);
  template <size_t... FL> static constexpr auto eval_table(std::index_sequence<FL...>);
  void break_bonds(int i, const std::vector<int> &gone);
  double fracture_energy(int i, const TLSPH::Mat3 &s, double e) const;
  void tally_hourglass_work(bool advance);
  void resolve_partners();
  void check_coincident(const int *ilist, int inum, const int *numneigh, int *const *firstneigh);
  bool correct_gradients(int i);
  static bool well_shaped(const TLSPH::Mat3 &M, int n, int dim);
  static double damping_dt_limit(const TLSPH::Mat3 &damp, double mi);
  double reset_up, reset_length;
  int nmax_trip;
  void report_bad(const std::vector<tagint> &, const char *);
  double support_radius(int i) const;
  std::vector<double> l0_local;    // l0 = V0^(1/dim) per local particle (refresh_spacing)
  bool spacing_stale;
  void refresh_spacing();
  bool consistency_on;          // some type has the volume-consistency penalty
  std::vector<double> cfac;     // per local and ghost atom: consistency factor P
  std::vector<double> xref;     // per local and ghost atom: reference position X0 (3)
  // what the consistency terms use until the next reneighbouring: each particle's
  // neighbours of its affine sum (consistency_near) with the F they were chosen with, and
  // the pairs of phi and the central forces (consistency_pairs)
  struct Near {
    std::vector<std::vector<int>> j;        // per local atom, in neighbour-list order
    std::vector<std::vector<int>> pairs;    // per local atom i, its pair partners j > i
    std::vector<TLSPH::Mat3> F;             // the F the affine neighbours were chosen with
    std::vector<double> slack2;             // |F - that F|^2 below which they hold (< 0: none)
    std::vector<double> xbuild, h;          // positions at the last reneighboring (3), supports
    std::vector<double> v0;                 // reference volumes, local and ghost atoms
    std::vector<double> phi;                // per local atom, this step (consistency_phi)
    bool stale = true;                      // reneighbored or supports changed since the choice
  } near;
  void consistency_near(int i, const TLSPH::Mat3 &F);
  void consistency_pairs();
  void consistency_phi();
  enum { FAILED, CONSISTENCY, REFERENCE } comm_mode = FAILED;    // forward comm
  void consistency_prepare();
  TLSPH::Mat3 consistency_stress(int i, const TLSPH::Mat3 &F);
  void consistency_forces();
};

}    // namespace LAMMPS_NS

#endif
#endif
