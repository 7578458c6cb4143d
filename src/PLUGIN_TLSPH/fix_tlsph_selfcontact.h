/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: fix tlsph/selfcontact
   Penalty contact between particles that are not reference partners (folds, laps, cold
   shuts, separate bodies), with the Hertz law of fix tlsph/die; counts new contacts.
------------------------------------------------------------------------- */

#ifndef LMP_FIX_TLSPH_SELFCONTACT_H
#define LMP_FIX_TLSPH_SELFCONTACT_H

#include "fix.h"

#include <vector>

namespace LAMMPS_NS {

class FixTLSPHSelfContact : public Fix {
 public:
  FixTLSPHSelfContact(class LAMMPS *, int, char **);
  ~FixTLSPHSelfContact() override;
  int setmask() override;
  void init() override;
  void init_list(int, class NeighList *) override;
  void setup(int) override;
  void post_force(int) override;
  double compute_vector(int) override;

  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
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

 private:
  enum { FX = 0, NCONTACT = 3, NCOL = 4 };    // per-atom: contact force, contacts now
  double Ec, Hp, radius, damping;
  class FixTLSPHState *state;
  class NeighList *list;
  double **peratom;
  std::vector<double> rad;                    // contact radius R of local and ghost atoms
  std::vector<int> first, cand;               // non-partner candidates of each owned atom
  double events;                              // new self-contacts so far (this rank)
  double econtact;                            // energy taken up by the contacts (this rank)
  double tally[4];    // particles in contact, pairs x 2, max overlap, stored energy x 2
  double global[6];
  int reduced;
  int prev_read = 0;    // 1 from read_restart until the first step: setup keeps the last forces

  void update_radii();
  void build_candidates();
  bool is_partner(int, int) const;
};

}    // namespace LAMMPS_NS

#endif
