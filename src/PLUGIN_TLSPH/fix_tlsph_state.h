/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: per-atom TLSPH state (reference configuration, stress history,
   reference partners with their constant bond data). Migrates and restarts with atoms;
   its restart record also carries the energy tallies it keeps for the pair.
------------------------------------------------------------------------- */

#ifndef LMP_FIX_TLSPH_STATE_H
#define LMP_FIX_TLSPH_STATE_H

#include "fix.h"

namespace LAMMPS_NS {

class FixTLSPHState : public Fix {
 public:
  // columns of the per-atom state array (also the fix's per-atom output, 1-based in f_ID[N])
  enum Column {
    X0 = 0,           // reference position, unwrapped (3)
    VOL0 = 3,         // reference volume
    VOLINIT = 4,      // volume in the initial configuration (mass / rho0)
    SDEV = 5,         // deviatoric Cauchy stress in the unrotated frame: xx yy zz xy xz yz (6)
    EPSP = 11,        // equivalent plastic strain
    EPSP_RATE = 12,   // equivalent plastic strain rate
    NPARTNER = 13,    // number of reference partners (stored as double for output)
    FTOT = 14,        // deformation gradient at the last reference reset, row-major (9)
    NRESET = 23,      // number of reference resets this particle took part in
    TEMP = 24,        // temperature (Johnson-Cook softening, plastic heating)
    NBROKEN = 25,     // number of broken bonds (their partner tags follow the active ones)
    HGPREV = 26,      // total hourglass force on the particle in the last step (3), kept
                      // only for the trapezoid of the hourglass work
    PHI0 = 29,        // SPH volume fraction sum_j V_j W in the initial configuration
                      // (compute tlsph/density divides the current one by it)
    CROWD = 30,       // volume-consistency ratio carried over the reference resets (the
                      // product of each reference period's ratio; 1 at the start)
    SHAPE = 31,       // the particle's cell in the frame of the last reset, C (symmetric:
                      // xx yy zz xy xz yz): its current shape is F C F^T; C = F_total
                      // F_total^T unless fix tlsph/die surface yes limits its aspect (6)
    FAILED = 37,      // 1 once a failure criterion of the particle is met (tlsph_failure.h):
                      // its bonds separate from the next step on
    DAMAGE = 38,      // Johnson-Cook damage, the sum of d(eps_p) / eps_f (failure johnson_cook)
    FTOT_LOST = 39,   // 1 once a reset found the particle's F not invertible (det F <= 0): its
                      // FTOT was not updated, so its cumulative strain is no longer valid
    NSTATE = 40
  };
  // the columns by name (compute tlsph/history): a sub-model's history is appended here
  // with a name, so that its column numbers and the documented ones never move
  struct Named {
    const char *name;
    int first, width;
  };
  static constexpr Named NAMED[] = {
      {"x0", X0, 3},          {"vol0", VOL0, 1},
      {"volinit", VOLINIT, 1}, {"sdev", SDEV, 6},
      {"plastic_strain", EPSP, 1}, {"plastic_strain_rate", EPSP_RATE, 1},
      {"partners", NPARTNER, 1}, {"ftot", FTOT, 9},
      {"resets", NRESET, 1},   {"temperature", TEMP, 1},
      {"broken_bonds", NBROKEN, 1}, {"hourglass_force", HGPREV, 3},
      {"phi0", PHI0, 1},       {"consistency", CROWD, 1},
      {"cell", SHAPE, 6},     {"failed", FAILED, 1},
      {"damage", DAMAGE, 1},  {"ftot_lost", FTOT_LOST, 1}};
  // per-bond constant data, NBOND doubles per partner
  enum BondColumn {
    B_WL = 0,    // partner volume times kernel value over the reference length, V_j W(|X_ij|) / |X_ij|
    B_DW = 1,    // kernel slope W'(|X_ij|)
    B_G = 2,     // corrected gradient g_ij = V_j M_i^-T grad W(X_ij)  (3)
    B_DX = 5,    // reference separation X_ij = X_j - X_i (3)
    B_V = 8,     // partner volume V_j
    NBOND = 9
  };

  FixTLSPHState(class LAMMPS *, int, char **);
  ~FixTLSPHState() override;
  int setmask() override;
  void init() override;

  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  double memory_usage() override;
  int ntags(int i) const { return npartner[i] + static_cast<int>(state[i][NBROKEN]); }

  void set_maxpartner(int);    // global partner capacity; discards partner data
  void grow_partners(int);     // raise the partner capacity, keeping partner data
  void forward_volume();       // ghost atoms get VOL0 (needed to build bond data)

  // a bond to a mirror image (fix tlsph/symmetry) stores its partner's ID as
  // -(8 ID + the planes it crosses, bit 1 << axis each); a bond within the part the ID
  static tagint partner_key(tagint id, int planes) { return planes ? -(8 * id + planes) : id; }
  static tagint partner_id(tagint key) { return key > 0 ? key : (-key) / 8; }
  static int partner_planes(tagint key) { return key > 0 ? 0 : static_cast<int>((-key) % 8); }
  tagint key_of(int j) const;    // the key of local or ghost atom j as a partner

  double **state;      // nmax x NSTATE
  int *npartner;       // number of partners of each owned atom
  tagint **partner;    // nmax x maxpartner: active partner tags, then broken-bond tags
  double **bond;       // nmax x maxpartner*NBOND constant bond data
  int **jlocal;        // nmax x maxpartner local index of each partner (rebuilt on reneighbor)
  int maxpartner;
  int built;           // 1 once partners and bond data are current (build or restart)
  double volume_given; // reference volume from the volume keyword, 0 if from mass/rho0
  class FixTLSPHSymmetry *mirror;    // the symmetry planes' images, if any (found at init)

  // this rank's energy tallies: pair tlsph adds into them every step once compute
  // tlsph/energy asked for them; the works continue across restarts (their totals on rank 0)
  struct Tally {
    double plastic = 0.0, viscous = 0.0, hourglass = 0.0;    // work of each sink
    double fracture = 0.0;    // stored energy the broken bonds took with them
    double elastic = 0.0;     // stored elastic energy of this rank's particles, last step
  };
  Tally tally;

 private:
  int nmax;
  int pack_atom(int, double *);
  int unpack_atom(int, const double *);
  void update_maxexchange();
};

}    // namespace LAMMPS_NS

#endif
