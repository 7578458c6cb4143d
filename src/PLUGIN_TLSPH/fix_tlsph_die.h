/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: fix tlsph/die
   A rigid die read from an STL file: prescribed translation, penalty contact with the
   particles of the group (Hertz-type normal law, damping, Coulomb and friction-factor
   friction with per-particle stick/slip history), die reaction, die-fill map as VTP.
------------------------------------------------------------------------- */

#ifndef LMP_FIX_TLSPH_DIE_H
#define LMP_FIX_TLSPH_DIE_H

#include "fix.h"
#include "tlsph_die_surface.h"

#include <array>
#include <string>
#include <vector>

namespace LAMMPS_NS {

class FixTLSPHDie : public Fix {
 public:
  FixTLSPHDie(class LAMMPS *, int, char **);
  ~FixTLSPHDie() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  void end_of_step() override;
  double compute_vector(int) override;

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
  double memory_usage() override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;

 private:
  // per-atom columns: 1-3 contact force, 4 in-contact flag (output); 5-7 friction history;
  // 8-10 the force the die put on the atom last step (with surface loads also as a partner)
  enum { FX = 0, FLAG = 3, HIST = 4, FAPPLIED = 7, NCOL = 10, NOUT = 4 };
  enum class Motion { NONE, VELOCITY, MOVE };
  struct Component {    // one motion component: a constant or an equal-style variable
    double value = 0.0;
    std::string var;
    int ivar = -1;
  };
  using Contact = TLSPH::DieSurface::Contact;

  // geometry: the placed mesh (die frame = lab frame at zero displacement), its search
  std::string file;
  TLSPH::DieSurface surface;
  bool oriented = false;    // the facets' normals point out of the die (its inside known)

  // motion
  Motion motion;
  Component comp[3];
  double stroke;
  TLSPH::Vec3 disp, vel, vcmd, step_disp;

  // contact law
  double Ec, Hp, radius, damping, mu, mfactor, kshear;
  class FixTLSPHState *state;
  // surface load: the contact acts at the particle's surface point x_i + F_i d, spread
  // over i and its partners with the weights of that extrapolation (pair tlsph's)
  bool surface_load;
  double aspect;    // largest ratio of the cell's principal half-axes (0: no limit)
  class PairTLSPH *pair;
  std::vector<double> fload;    // those forces on local and ghost atoms, this step
  std::vector<std::pair<int, double>> wts, wfirst;    // a contact's, the nearest one's weights

  // per-atom and per-face data
  double **peratom;
  double **out;    // the output columns (FX..FLAG) alone, contiguous with NOUT per row, as
                   // LAMMPS's library and numpy interfaces read array_atom
  std::vector<double> face_fn, face_touched, face_pen;
  int face_steps;

  // VTP die-surface map
  int vtp_every;
  std::string vtp_prefix;

  // tallies of this rank: force on the particles, contacts, max penetration, work done
  // on the particles; energy taken up by the contact, stored in it now, friction work
  double fsum[3], fsum_prev[3], ncontact, maxpen, work, econtact, estored, efriction;
  int prev_read = 0;    // 1 from read_restart until the first step: setup keeps the last forces
  // the global vector (documented, 1-based for users): reaction force, die displacement,
  // die velocity, contact work, particles in contact, die fill, largest overlap, contact
  // energy, stored contact energy, friction work
  enum { REACTION = 0, DISP = 3, VEL = 6, WORK = 9, NCONTACT = 10, FILL = 11, MAXPEN = 12,
         ECONTACT = 13, ESTORED = 14, EFRICTION = 15, NGLOBAL = 16 };
  double global[NGLOBAL];
  int reduced, fill_reduced;
  std::vector<Contact> cand, accepted;
  std::vector<double> rad;    // contact distance R of each local particle, this step

  void parse_keywords(int, char **);
  void parse_component(const std::string &, const char *, Component &);
  void load_mesh(double, const TLSPH::Vec3 &, double, const TLSPH::Vec3 &);
  void advance_motion();
  TLSPH::Vec3 eval_components();
  double contact_radius(int) const;
  void update_index();
  void contact(int);
  TLSPH::Mat3 cell_shape(int, const TLSPH::Mat3 &, const TLSPH::Vec3 &);
  void apply(const std::vector<std::pair<int, double>> &, const TLSPH::Vec3 &);
  void blend_weights(std::vector<std::pair<int, double>> &, double) const;
  void limit_weights(std::vector<std::pair<int, double>> &) const;
  TLSPH::Vec3 point_velocity(const std::vector<std::pair<int, double>> &) const;
  TLSPH::Vec3 friction(double *, const TLSPH::Vec3 &, double, const TLSPH::Vec3 &, double, int);
  void tally_contact_energy(bool);
  void reduce_tallies();
  double fill_fraction();
  void write_vtp();
};

}    // namespace LAMMPS_NS

#endif
