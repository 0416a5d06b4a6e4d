// The SPH solver for elastic-plastic solids under impact (seed eqs. 7-12, physics.md):
// leapfrog (kick-drift-kick) time integration with a compatible energy update that keeps
// kinetic + internal energy conserved to round-off, quiet-particle skipping, checkpoints.
#pragma once
#include "common/core/particles.hpp"
#include "common/parallel/comm.hpp"
#include "common/physics/eos.hpp"
#include "common/physics/failure.hpp"
#include "common/physics/neighbours.hpp"
#include "common/physics/strength.hpp"
#include "common/physics/thermal.hpp"
#include "common/scene/scene.hpp"

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace sph {

struct PairIn; // packed pair-loop inputs (solver_ptrs.hpp)
struct AccIn;
struct PairT;
struct AsIn;
struct PairConsts; // the constants of a force pass (pair/geometry.hpp)
struct PairLoops;  // the pair loops of an effect set (pair_loops.hpp)

/// Global sums of the state, for the diagnostics log and the conservation tests.
struct Diagnostics {
  std::int64_t step = 0;
  double time = 0, dt = 0;
  std::string dt_limiter;
  std::uint64_t n = 0, n_active = 0;
  double mass = 0, px = 0, py = 0, pz = 0, e_kin = 0, e_int = 0;
  double removed_mass = 0, removed_e_kin = 0, removed_e_int = 0;
  std::uint64_t removed_count = 0;
  double v_max = 0; ///< largest particle speed |v| (m/s), for the stability checks
  double e_total() const { return e_kin + e_int; }
};

/// Per-material parameters flattened for the hot loops (SI).
struct MaterialParams {
  EosParams eos;
  StrengthParams strength;
  FailureParams failure;
  ThermalParams thermal; ///< temperature above the reference isentrope, melt curve
};

class Solver {
public:
  /// Sets the run up from a scene and the particle file's contents. Throws InputError when
  /// the particles do not fit the scene (unknown material, missing columns, bad values).
  /// On a communicator of several ranks each rank passes its share of the particles (any
  /// share: the first list rebuild moves every particle to the rank that owns its region) and
  /// every call below except the accessors is collective (docs/mpi.md).
  Solver(const Scene& scene, ParticleStore particles, Comm comm = Comm());

  /// Advances one time step.
  void step();
  /// Advances until `t_end` (or the step limit); `on_step` is called after each step.
  void advance_to(double t_end, const std::function<bool(const Solver&)>& on_step = {});

  double time() const { return time_; }
  std::int64_t step_count() const { return step_; }
  double last_dt() const { return dt_; }
  const std::string& dt_limiter() const { return limiter_; }
  std::uint64_t active_count() const { return n_active_; }

  /// Diagnostics of the current state (order-independent of the thread count).
  Diagnostics diagnostics() const;

  /// The state, with pressure and sound speed refreshed for output. On several ranks: this
  /// rank's particles, rows [0, owned_count()), followed by ghost copies of its neighbours'.
  ParticleStore& particles() { return ps_; }
  const ParticleStore& particles() const { return ps_; }
  /// Recomputes p, c and T at the current (rho, e) so snapshots show the end-of-step state.
  void refresh_output_fields();

  /// Stores the run scalars a restart needs into particles().meta.attrs.
  void store_restart_attrs();
  /// Stages: retires `body`. Its main piece (the most massive set of its particles linked
  /// within kRetireLink lattice spacings, e.g. a plate with its hole) leaves the run and is
  /// returned; the detached rest (its fragments in the debris cloud) stays in the run. On several
  /// ranks rank 0 gets the piece (as gather()), the others an empty set. `debris`, if given,
  /// receives the number of the body's particles left in the run (on every rank).
  ParticleStore retire_body(int body, std::uint64_t* debris = nullptr);
  /// Link distance of a retired body's main piece, in lattice spacings (sphpost's pieces too).
  static constexpr double kRetireLink = 1.5;

  const Comm& comm() const { return comm_; }
  /// Particles this rank owns (all of them on one rank).
  std::uint64_t owned_count() const { return n_own_; }
  /// Ghost copies of other ranks' particles this rank holds (0 on one process; mirror images of
  /// symmetry planes not counted).
  std::uint64_t ghost_count() const { return mirror_from_ > n_own_ ? mirror_from_ - n_own_ : 0; }
  /// Particles on all ranks (as of the last list rebuild or removal).
  std::uint64_t global_count() const { return n_global_; }
  /// Collective: the persisted columns (kWrite or kCheckpoint) of every rank's rows of `local`
  /// (this solver's own particles when null) on rank 0, in the row order one process would
  /// have, with this solver's metadata; an empty store on the other ranks.
  ParticleStore gather(const ParticleStore* local = nullptr) const;
  /// Collective: the rows gather() would put on rank 0, spread over the ranks instead: rank r
  /// holds rows [first, first + size) of the row order one process has, every rank this
  /// solver's metadata; `total` gets the number of rows of all ranks. The ranks' shares are
  /// ranges of a sample sort (64 samples a rank), so a share is about the rank's own row count.
  ParticleStore output_share(std::uint64_t& first, std::uint64_t& total,
                             const ParticleStore* local = nullptr) const;

  /// The von Mises stress of the deviatoric stress that the last force pass used for owned
  /// particle i (recovered from its packed row, s = (S - p I)/rho^2): for tests and diagnostics.
  double force_stress_von_mises(std::uint64_t i) const;

  const NeighbourGrid& grid() const { return grid_; }
  const Scene& scene() const { return scene_; }
  std::uint64_t memory_bytes() const;
  std::uint64_t pair_evaluations() const { return pair_evals_; }
  /// Particle evaluations of this process's steps so far (the active particles of each step),
  /// and what power-of-two time bins would have needed for the same steps: each particle
  /// evaluated every 2^k steps, k = floor(log2(dt_i / dt)) for its own step dt_i (compute_dt's
  /// rules), without a neighbour limiter, so an upper bound of what individual time steps save
  /// (docs/performance.md, "What individual time steps could save").
  double evaluated_particle_steps() const { return evals_; }
  double binned_particle_steps() const { return bin_evals_; }
  /// Neighbour-list builds in this process so far.
  std::uint64_t list_rebuilds() const { return rebuilds_; }
  /// The common list skin now, in smoothing lengths (a particle moving fast against the reference
  /// motion gets a thicker one of its own, rebuild): from kSkinMin tenths of h, adapted at each
  /// list build to how long the lists lasted (next_skin_tenths), kept in checkpoints.
  double list_skin() const { return 0.1 * skin10_; }
  static constexpr int kSkinMin = 3, kSkinMax = 6;
  /// Per-particle skins (rebuild): sized for kSkinSteps steps of the particle's speed relative to
  /// the lists' reference motion (the median velocity), up to kSkinCapTenths tenths of its h.
  static constexpr int kSkinSteps = 8, kSkinCapTenths = 12;
  /// Slabs of the force and energy loops (force_pass): at least kSlabMin particles, and at most
  /// kSlabsMax of them.
  static constexpr std::uint64_t kSlabMin = 4096, kSlabsMax = 1024;
  /// The lists' reference motion (m/s; the median velocity at the last build) and its
  /// displacement since then (m): the skins are sized, and displacements measured, against it.
  const std::array<double, 3>& list_reference_velocity() const { return ref_v_; }
  const std::array<double, 3>& list_reference_displacement() const { return ref_d_; }

private:
  // Construction (solver.cpp) and restart (checkpoint.cpp).
  void check_input();
  void resolve_materials();
  void resolve_porosity();
  void check_rows() const;
  void resolve_interactions();
  void set_periodic_box();
  void start_fresh();
  void restore_checkpoint();
  void read_restart_attrs();
  void read_restart_skin();
  void read_restart_cell_axes();
  void setup_columns();
  void bind();
  // Neighbour lists (lists.cpp).
  void rebuild();
  bool needs_rebuild(double dt) const;
  void reference_velocity(double* cv) const;
  void remove_outside();
  // The step (integrator.cpp).
  void first_evaluation();
  void kick_drift(double dt);
  void force_pass(double dt);
  void mark_active(bool skip);
  PairConsts pair_consts(double dt) const;
  void bind_support_masks();
  std::vector<std::uint64_t> force_slabs() const;
  void slab_passes(const std::vector<std::uint64_t>& slabs, const PairConsts& K,
                   const PairLoops& loops);
  void whole_pass(bool store, const PairConsts& K, const PairLoops& loops);
  void compute_dt();
  void prepare(double dt);
  void packed_rows(PairIn*& q, AccIn*& qa, AsIn*& qs);
  void post_kick2(double dt);
  [[noreturn]] void fail_particle(std::uint64_t i, const std::string& what);
  void check_finite_rates();

  Scene scene_;
  ParticleStore ps_;
  std::vector<MaterialParams> mats_;
  std::vector<double> bulk_; ///< per material: rho0 c0^2, the contact stiffness (pressure pairs)
  std::vector<double> rho_floor_; ///< per material: physics.density_floor x rho0
  /// Per body of the file: its P-alpha crush curve (alpha0 = 1: not homogenised).
  std::vector<PorousParams> porous_;
  NeighbourGrid grid_;
  PeriodicBox box_;
  int skin10_ = kSkinMin;
  std::int64_t last_build_step_ = -1; ///< the step of the last list build that adapted the skin
  /// The lists' reference motion (reference_velocity, at the last build) and its displacement
  /// since then: skins are sized, and displacements measured, against it (kept in checkpoints).
  std::array<double, 3> ref_v_{}, ref_d_{};
  void adapt_skin();
  double time_ = 0, dt_ = 0;
  std::int64_t step_ = 0;
  std::string limiter_;
  std::uint64_t n_active_ = 0;
  std::uint64_t pair_evals_ = 0;
  double evals_ = 0, bin_evals_ = 0;
  std::uint64_t rebuilds_ = 0;
  bool initialised_ = false;
  bool prepared_ = false;  ///< prepare has evaluated every particle once in this process
  bool compatible_ = true; ///< compatible energy update (run.energy_update)
  std::array<double, 3> dom_lo_{}, dom_hi_{};
  double removed_mass_ = 0, removed_ekin_ = 0, removed_eint_ = 0;
  std::uint64_t removed_count_ = 0;
  std::vector<std::uint8_t> pressure_only_; // [body * n_bodies + body]
  bool any_pressure_only_ = false;
  /// Dormant bodies: every particle undisturbed, in one uniform motion, and nothing of another
  /// body within reach. They are left out of the neighbour lists and only drift; they wake
  /// (for good) at the list rebuild where anything comes within cutoff + skin of their box.
  std::vector<std::uint8_t> dormant_;
  std::vector<std::uint8_t> skip_;
  void initial_dormancy(); // stages.cpp
  void update_dormancy(double reach);

  // Domain decomposition (distributed.cpp). Regions are boxes from recursive coordinate
  // bisection; ghosts are copies of other ranks' particles within the list cutoff of this
  // rank's region, appended after the owned rows and refreshed field by field each step.
  struct Region {
    std::array<double, 3> lo, hi;
  };
  Comm comm_;
  std::uint64_t n_own_ = 0, n_global_ = 0, next_id0_ = 0;
  std::vector<Region> regions_;
  std::vector<std::vector<std::uint32_t>> ghost_send_; // per rank: owned rows sent as ghosts
  std::vector<std::uint64_t> ghost_from_;              // per rank: first ghost row (+ end)
  int owner_of(double x, double y, double z) const;
  void drop_ghosts();
  double cost_weight(std::uint64_t i) const;
  void decompose();
  bool migrate(bool by_reference_positions);
  void distribute(bool by_reference_positions);
  void make_ghosts(double cutoff);
  void refresh_ghosts(int round);
  void sort_owned(const double* x, const double* y, const double* z, double cutoff);
  void global_bounds(double* lo, double* hi) const;
  void choose_cell_axes(double cutoff);
  bool axes_chosen_ = false; ///< the grid's axis order is fixed for the run

  // Symmetry planes (symmetry.cpp): mirror images of the owned particles and the MPI ghosts
  // within the list cutoff of the planes (and of their intersections), appended after the
  // ghosts, their state the reflection of their source row's, refreshed after the ghosts.
  std::uint64_t mirror_from_ = 0;         ///< first mirror row
  std::vector<std::uint32_t> mirror_src_; ///< per mirror row: its source (owned or ghost) row
  std::vector<std::uint8_t> mirror_mask_; ///< per mirror row: reflected axes (bit a = axis a)
  void check_symmetry_side() const;
  void reflect_crossed();
  void make_mirrors(double cutoff);
  void refresh_mirrors(int round);
  void wall_friction(double dt);

public:
  /// Number of bodies currently dormant (for tests and the progress line).
  int dormant_bodies() const;
  /// The cells' axis order chosen for this run (NeighbourGrid::set_axes), the slowest first.
  CellAxes cell_axes() const { return grid_.axes(); }
  /// Caps the store of pair terms of the compatible energy update (`run.store_pair_terms`) at
  /// `bytes` (default: a quarter of the machine's memory, shared by the ranks); particles beyond
  /// it have their terms recomputed, with the same results. For tests and memory-bound runs.
  void limit_pair_store(std::uint64_t bytes);
  /// Bytes the store of pair terms holds now.
  std::uint64_t pair_store_bytes() const;
  /// Sets the smallest slab of the force and energy loops (default kSlabMin particles; for tests).
  void set_slab_min(std::uint64_t n) { slab_min_ = n; }
  /// Slabs of the last force pass (0: the whole pass at once; force_pass).
  std::uint64_t last_slabs() const { return last_slabs_; }

private:
public:
  struct Ptrs; ///< raw column pointers for the hot loops (solver_ptrs.hpp)
private:
  std::unique_ptr<Ptrs> p_;
  ColumnVec<PairIn> pk_;           ///< packed pair-loop inputs (solver_ptrs.hpp), rebuilt each pass
  ColumnVec<AccIn> pka_;           ///< packed accelerations for the compatible energy pass
  ColumnVec<AsIn> pks_;            ///< packed artificial stress (with it on)
  ColumnVec<std::uint64_t> smask_; ///< kernel-support bits of the list entries (Ptrs)
  ColumnVec<std::uint32_t> smask_off_;          ///< each particle's first word in smask_
  std::uint64_t smask_gen_ = ~std::uint64_t(0); ///< the list build smask_off_ was made for
  ColumnVec<PairT> tst_;            ///< stored pair terms of the compatible energy update (Ptrs)
  ColumnVec<std::uint32_t> toff_;   ///< each particle's first block in tst_ (or kNoStore)
  std::uint64_t tstore_budget_ = 0; ///< most blocks tst_ may take (a share of the memory)
  std::uint64_t tnext_ = 0;         ///< blocks of tst_ handed out in this pass
  std::uint64_t slab_min_ = kSlabMin, last_slabs_ = 0;
  /// Grows the store of pair terms to `parts` parts of `need` blocks (and 1/8 more), within the
  /// budget, when it is smaller (force_pass: the whole pass, or each of the two slabs' halves).
  void grow_store(std::uint64_t need, std::uint64_t parts);

public:
  ~Solver();
  Solver(Solver&&) noexcept;
};

/// The list skin (tenths of h) for the next lists, given the skin of the last ones and how many
/// steps they lasted: 0.1 h thicker when they lasted at most 4 steps, thinner when 16 or more,
/// within Solver::kSkinMin .. kSkinMax.
int next_skin_tenths(int skin10, std::int64_t lasted);

/// Builds MaterialParams for a material and the scene's physics switches.
MaterialParams make_material_params(const Material& m, const PhysicsSpec& ph);

} // namespace sph

namespace sph {
/// Collective: per body, `dormant` becomes the AND over the ranks (false where ranks holding the
/// body saw different velocities); `v0` and `seen` become those of the first rank holding it.
void agree_bodies(const Comm& comm, std::vector<std::uint8_t>& dormant,
                  std::vector<std::array<double, 3>>& v0, std::vector<std::uint8_t>& seen);
} // namespace sph
