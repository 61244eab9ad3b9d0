//! Command-line interface: argument parsing, dispatch, and the edge where library errors
//! become messages on stderr and exit codes (0 success, 1 analysis failure, 2 usage/input).
//! The CLI never computes: it calls the library and hands results to `report`.
//!
//! One file per subcommand (`linearize.rs`, `modes.rs`, ...), each with its `Args` struct and
//! a `run(&Args) -> Result<String, Failure>`; adding a subcommand touches this file in three
//! places only: the `mod` line, the `Command` variant and the `match` arm in [`run`].

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

use clap::{CommandFactory, FromArgMatches};
use phugoid::aircraft::{self, Aircraft, Axes, Model};
use phugoid::choice::Choice;
use phugoid::error::{Classify, ErrorKind};
use phugoid::flight_condition::{
    ConditionError, ModelOptions, PreparedModels, TrimRequest, prepare_models,
};
use phugoid::linear::{Form, StateSet};
use phugoid::report::{self, Format};
use phugoid::units::{Dimension, Quantity, UnitSystem, ValueList};

mod allocate;
mod completions;
mod design;
mod equivalent_lateral;
mod equivalent_system;
mod flying_qualities;
mod inertia;
mod init;
mod interrupt;
mod inversion;
mod linearize;
mod man;
mod merge;
mod modes;
mod orbital;
mod output;
mod resume;
mod root_locus;
mod rotate;
mod simulate;
mod sweep;
mod table;
mod transfer;
mod trim;

use completions::CompletionsArgs;
use flying_qualities::FlyingQualitiesArgs;
use init::InitArgs;
use linearize::LinearizeArgs;
use man::ManArgs;
use modes::ModesArgs;
use transfer::TransferArgs;
use trim::TrimArgs;

/// Exit code for an analysis that could not be carried out.
const EXIT_ANALYSIS: i32 = 1;
/// Exit code for bad usage or bad input files.
const EXIT_INPUT: i32 = 2;

#[derive(Parser)]
#[command(
    name = "phugoid",
    version,
    about = "Aircraft flight dynamics from the command line: trim, linear models, modes, transfer \
             functions, flying qualities and near-orbital long-period modes from TOML aircraft \
             definitions.",
    after_help = "Examples:\n  phugoid linearize aircraft/a4-skyhawk.toml\n  phugoid modes \
                  aircraft/a4-skyhawk.toml\n  phugoid flying-qualities aircraft/a4-skyhawk.toml \
                  --class IV --phase GA\n  phugoid trim aircraft/f16.toml --speed 502ft/s \
                  --linearize\n\nAircraft file format: \
                  docs/aircraft-format.md. Output shapes: docs/output.md."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Write the data to this file instead of stdout (atomically; never over an input file).
    /// (`--output` names output signals in `transfer`: the file option is `-o`.)
    #[arg(short = 'o', long = "output-file", global = true, value_name = "FILE")]
    output_file: Option<PathBuf>,
}

#[derive(Subcommand)]
enum Command {
    /// Dimensional (or non-dimensional) longitudinal and lateral-directional A and B matrices.
    #[command(after_help = "Examples:\n  \
        phugoid linearize aircraft/a4-skyhawk.toml\n      \
            A-4 matrices of Durham §10.1.1 and §10.2.1, states (u, alpha, q, theta), (beta, p, r, phi)\n  \
        phugoid linearize aircraft/a4-skyhawk.toml --states velocity --units si\n      \
            eqs. 8.11-8.12 in (u, w, q, theta), (v, p, r, phi), SI units\n  \
        phugoid linearize aircraft/a4-skyhawk.toml --form nondimensional\n      \
            eqs. 8.13-8.14, time in units of c/2V\n  \
        phugoid linearize aircraft/a4-skyhawk.toml --format csv > a4.csv\n      \
            one row per matrix entry (docs/output.md)\n  \
        phugoid linearize aircraft/a4-skyhawk.toml --derivatives\n      \
            X_u, Z_w, M_q, L_p, N_r, ... (eqs. 8.6, 8.9, app. B), also divided by m or I; m-hat, I-hat\n  \
        phugoid linearize aircraft/twin-engine.toml --derivatives --units si --format csv\n      \
            one row, a column per derivative with its unit (x_u_n_s_m, x_u_per_m_1_s, ...)")]
    Linearize(LinearizeArgs),
    /// Modes: eigenvalues, natural frequency, damping, periods, identification (Durham ch. 9-10).
    #[command(after_help = "Examples:\n  \
        phugoid modes aircraft/a4-skyhawk.toml\n      \
            short period, phugoid, Dutch roll, roll, spiral (Durham Tables 10.1, 10.3)\n  \
        phugoid modes aircraft/a4-skyhawk.toml --eigenvectors --scaled --sensitivity\n      \
            eigenvectors with u/V, q c/2V, ... (§10.1.3) and the sensitivity matrix (eq. 9.13)\n  \
        phugoid modes aircraft/a4-skyhawk.toml --approximations\n      \
            §9.4.2 and literal (eqs. 10.1-10.6) approximations beside the exact roots\n  \
        phugoid modes aircraft/a4-skyhawk.toml --approximations --eigenvectors --model-name lateral\n      \
            each approximation's eigenvector (beta, r; p; phi) beside the exact one on the same states\n  \
        phugoid modes aircraft/a4-skyhawk.toml --model-name longitudinal --response 2 --duration 120s --format csv\n      \
            time history of the phugoid alone (x(0) = Re v, eq. 9.8)\n  \
        phugoid modes aircraft/a4-skyhawk.toml --modal-form\n      \
            modal matrix M, M^-1 A M in real block form and M^-1 B (each input's drive of each mode)\n  \
        phugoid modes aircraft/m2-f2.toml --format json")]
    Modes(ModesArgs),
    /// MIL-F-8785C flying-qualities Levels (with MIL-STD-1797A differences), Durham ch. 11.
    #[command(after_help = "Examples:\n  \
        phugoid flying-qualities aircraft/a4-skyhawk.toml --class IV --phase GA\n      \
            Durham ch. 11 problem 1: every criterion the data allow, with Levels and margins\n  \
        phugoid flying-qualities aircraft/m2-f2.toml --class IV --category B --airspeed 450\n      \
            a state-space file (airspeed needed for n/alpha)\n  \
        phugoid flying-qualities aircraft/a4-skyhawk.toml --class IV --phase GA --require-level 1 --format csv\n      \
            for CI: exit code 1 when any criterion is worse than Level 1\n  \
        phugoid flying-qualities aircraft/a4-skyhawk.toml --class IV --phase GA --feedback elevator=0.222*q --actuator elevator=0.05s\n      \
            the augmented A-4: short period, CAP and 3.5.3 time delay from the fitted equivalent system")]
    FlyingQualities(FlyingQualitiesArgs),
    /// Low-order equivalent system of the pitch response (MIL-F-8785C 3.1.12, Durham §11.1.2): omega_sp, zeta_sp, K_theta, 1/T_theta2 and the equivalent time delay fitted to q (and n_z) of the augmented aircraft, with the mismatch and sensitivities.
    #[command(
        name = "equivalent-system",
        after_help = "Examples:\n  \
        phugoid equivalent-system aircraft/a4-skyhawk.toml\n      \
            the bare airframe: its own short period and q zero, tau = 0, mismatch 0\n  \
        phugoid equivalent-system aircraft/a4-skyhawk.toml --feedback elevator=0.222*q --actuator elevator=0.05s\n      \
            the A-4 pitch damper (Durham §12.2.2) with a 20 rad/s actuator: equivalent delay and mismatch\n  \
        phugoid equivalent-system aircraft/a4-skyhawk.toml --feedback elevator=0.222*q --actuator elevator=0.05s --fit q,nz --format csv\n      \
            q and n_z fitted together: quantity, unit, value, fixed, mismatch_rise_plus_10pct, ...\n  \
        phugoid equivalent-system aircraft/a4-skyhawk.toml --feedback elevator=0.222*q --actuator elevator=0.05s --fix-t-theta2 --format json\n      \
            1/T_theta2 held at the airframe's value; every result as JSON (docs/output.md)\n  \
        phugoid equivalent-system aircraft/a4-skyhawk.toml --fit p,beta --actuator aileron=0.05s\n      \
            lateral-directional: roll mode, spiral, Dutch roll and the equivalent roll delay from p and beta"
    )]
    EquivalentSystem(equivalent_system::EquivalentSystemArgs),
    /// Transfer functions, zeros, steady states, Bode, margins, time responses (Durham §9.5, §10.1.5, §10.2.5, app. D).
    #[command(after_help = "Examples:\n  \
        phugoid transfer aircraft/a4-skyhawk.toml --input throttle,elevator\n      \
            the 8 longitudinal transfer functions of eq. 10.3, zeros, DC gains, cancellations\n  \
        phugoid transfer aircraft/a4-skyhawk.toml --input elevator --steady-state -1deg\n      \
            final-value steady states of §10.1.5 (with existence checks)\n  \
        phugoid transfer aircraft/a4-skyhawk.toml --input elevator --output nz,gamma --bode --format csv\n      \
            Bode of derived outputs: freq_rad_s, mag_db, phase_deg\n  \
        phugoid transfer aircraft/m2-f2.toml --combine ari=aileron-0.423*rudder --input ari --output p\n      \
            eq. 12.40: roll rate per aileron-rudder interconnect (§12.2.4)\n  \
        phugoid transfer aircraft/a4-skyhawk.toml --input elevator --output theta --response step --amplitude -1deg --duration 60 --format csv\n      \
            step response by exact zero-order-hold discretization\n  \
        phugoid transfer aircraft/a4-skyhawk.toml --input elevator --output theta --bandwidth --feedback elevator=0.222*q --actuator elevator=0.05s\n      \
            MIL-STD-1797A pitch-attitude bandwidth and phase delay of the damped A-4")]
    Transfer(TransferArgs),
    /// Root locus of one loop u = k y + r: branches, breakaways, jw crossings, gains read off (Durham §12.2).
    #[command(
        name = "root-locus",
        after_help = "Examples:\n  \
        phugoid root-locus aircraft/a4-skyhawk.toml --input elevator --output q --zeta 0.7\n      \
            the pitch damper of §12.2.2: the gain k_q giving a short-period damping of 0.7\n  \
        phugoid root-locus aircraft/a4-skyhawk.toml --input elevator --output q --at \"-2.59+2.55j\"\n      \
            rlocfind at the printed roots (k_q = 0.222); add --plot FILE.svg for the figure\n  \
        phugoid root-locus aircraft/m2-f2.toml --combine ari=aileron-0.423*rudder --input ari --output p --sign negative --gain 0..1\n      \
            the M2-F2 aileron-rudder interconnect loop of §12.2.4 (Fig. 12.38)\n  \
        phugoid root-locus aircraft/a4-skyhawk.toml --input elevator --output q --format csv\n      \
            every point: gain, branch, real_rad_s, imag_rad_s, wn_rad_s, zeta (docs/output.md)"
    )]
    RootLocus(root_locus::RootLocusArgs),
    /// State-feedback design: LQR by the Riccati equation, pole placement (issue #15), the law and the closed-loop modes.
    #[command(after_help = "Examples:\n  \
        phugoid design aircraft/a4-skyhawk.toml --lqr --r elevator=1\n      \
            LQR of the A-4 longitudinal model with Q = I: K, the Riccati residual, closed-loop modes\n  \
        phugoid design aircraft/a4-skyhawk.toml --lqr --q alpha=10,q=1 --r elevator=1 --format csv\n      \
            the gains, one row per input and state (k_lqr of u = -K x, k_durham = -k_lqr)\n  \
        phugoid design aircraft/relaxed-stability-lateral.toml --place --poles=-2+2j,-2-2j,-3.5,-0.05\n      \
            pole placement with both inputs (Kautsky-Nichols-Van Dooren)\n  \
        phugoid design aircraft/relaxed-stability-longitudinal.toml --place --poles=-2+2j,-2-2j --measure alpha,q --format json\n      \
            alpha and q to the elevator, short period at -2 +- 2j (Durham problem 12.1(b)); add --write-law FILE to keep the law")]
    Design(design::DesignArgs),
    /// Trim a nonlinear model (level, climb, turn, pull-up, sideslip) and linearize it (Durham ch. 7-8).
    #[command(after_help = "Examples:\n  \
        phugoid trim aircraft/f16.toml --speed 502ft/s\n      \
            Stevens & Lewis nominal trim (Table 3.6-3): throttle, elevator, alpha, residuals\n  \
        phugoid trim aircraft/f16.toml --speed 130ft/s,200ft/s,300ft/s,500ft/s,800ft/s --format csv\n      \
            a sweep (Table 3.6-2), one row per condition, continuation between them\n  \
        phugoid trim aircraft/f16.toml --speed 502ft/s --altitude 10000ft --bank 60deg\n      \
            steady balanced turn at 60 deg bank (or --turn-rate 10deg/s, --load-factor 2)\n  \
        phugoid trim aircraft/f16.toml --speed 400ft/s --pull-up --load-factor 3\n      \
            instantaneous steady pull-up\n  \
        phugoid trim aircraft/twin-engine.toml --beta 10deg --gamma 0deg\n      \
            steady-heading sideslip (Durham ch. 7 problem 3)\n  \
        phugoid trim aircraft/f16.toml --speed 502ft/s --set nonlinear.x_cg_cbar=0.30 --linearize\n      \
            c.g. moved forward for this run; linear model at the trim")]
    Trim(TrimArgs),
    /// Spherical-Earth long-period modes at one altitude (Markopoulos, Mease & Vinh): equilibrium, 5x5 Jacobian, height/phugoid/angle-of-attack modes, approximations.
    #[command(after_help = "Examples:\n  \
        phugoid orbital aircraft/etkin-vehicle.toml --altitude 50000 --xu -2 --xr 0\n      \
            Etkin's vehicle with a turbojet (thrust proportional to density) at 50 km\n  \
        phugoid orbital aircraft/etkin-vehicle.toml --altitude 146000 --engine rocket --format json\n      \
            near the resonance altitude, everything as JSON (docs/output.md)")]
    Orbital(orbital::OrbitalArgs),
    /// Nonlinear 6-DOF time history of an aircraft flown from a trim with control inputs, of a [rigid_body] vehicle (NESC check cases), or of an [orbital] vehicle in circular flight, over a flat, spherical or WGS-84 Earth.
    #[command(after_help = "Examples:\n  \
        phugoid simulate aircraft/a4-skyhawk.toml --input \"elevator=doublet(1deg, at=1s, width=0.5s)\" --duration 60s --dt 1s --no-ground\n      \
            the A-4 from its reference trim: a 1 deg elevator doublet and the phugoid after it\n  \
        phugoid simulate aircraft/a4-skyhawk.toml --law pitch_damper --actuator elevator=0.05s --input \"elevator=doublet(1deg, at=1s, width=0.5s)\" --duration 10s --no-ground\n      \
            the same doublet with the file's pitch damper, through a 0.05 s actuator, closed around the nonlinear model\n  \
        phugoid simulate aircraft/a4-skyhawk.toml --feedback \"elevator = 0.222*q\" --actuator \"elevator=0.05s,rate=20deg/s\" --input \"elevator=doublet(5deg, at=1s, width=0.5s)\" --duration 4s --no-ground\n      \
            the damper through a rate-limited actuator: each entry into and exit from the limit is a warning\n  \
        phugoid simulate aircraft/f16.toml --trim \"--speed 502ft/s --altitude 10000ft\" --integrator rk4 --step 0.008333s --input \"elevator=3211(0.5deg, at=1s, width=0.3s)\" --format csv\n      \
            the F-16 at 120 Hz fixed-step RK4 with a 3-2-1-1 elevator input, every signal as CSV\n  \
        phugoid simulate aircraft/nesc/sphere.toml --earth wgs84 --format csv > case1.csv\n      \
            NESC case 1: dragless sphere from 30,000 ft, 30 s at 0.1 s, NESC column names\n  \
        phugoid simulate aircraft/nesc/brick.toml --earth wgs84 --signals eulerAngle_deg_Roll\n      \
            NESC case 2: tumbling brick, summary of one signal\n  \
        phugoid simulate aircraft/nesc/sphere-drag.toml --earth wgs84 --wind east=20ft/s\n      \
            NESC case 7: steady 20 ft/s wind toward the east\n  \
        phugoid simulate aircraft/nesc/sphere-drag.toml --wind east=-20ft/s --wind-shear east=0.003\n      \
            NESC case 8 (add --earth wgs84): eastward wind 0.003/s * h - 20 ft/s\n  \
        phugoid simulate aircraft/nesc/cannonball-east.toml --integrator rk4 --format json\n      \
            NESC case 9 on the flat Earth with fixed-step RK4 (0.01 s)\n  \
        phugoid simulate aircraft/etkin-vehicle.toml --altitude 50km --engine rocket --velocity-ned 0,5403.9,0 --duration 3000s --dt 10s\n      \
            Etkin's vehicle in circular flight over the sphere, 0.5 m/s fast: the phugoid (248 s) and the growing height mode of `phugoid orbital`")]
    Simulate(simulate::SimulateArgs),
    /// Sweep of the orbital analysis in altitude (figs. 2-3, 5, 10-15), with the omega^2 = 2 and near-resonance altitudes.
    #[command(
        name = "orbital-sweep",
        after_help = "Examples:\n  \
        phugoid orbital-sweep aircraft/etkin-vehicle.toml --altitude 0..200000:1000 --engine turbojet\n      \
            s, omega^2, K, lines A and B, roots of A, A_TT, A_RR and approximations (59)-(65)\n  \
        phugoid orbital-sweep aircraft/etkin-vehicle.toml --altitude 80000..180000:500 --xu -2 --xr 1 --format csv\n      \
            one row per altitude, unit-suffixed columns (docs/output.md)"
    )]
    OrbitalSweep(orbital::SweepArgs),
    /// Map of the plane of engine possibilities (X_u, X_r) at one altitude (figs. 4, 6-9).
    #[command(
        name = "engine-plane",
        after_help = "Examples:\n  \
        phugoid engine-plane aircraft/etkin-vehicle.toml --altitude 50000 --xu -10..10:0.5 --xr -10..10:0.5\n      \
            character map of the number of right-half-plane roots, lines A and B\n  \
        phugoid engine-plane aircraft/etkin-vehicle.toml --altitude 50km --xu -5..5:0.05 --xr -1..1:0.01 --format csv\n      \
            root counts, types, times to double/half and phugoid period at every point"
    )]
    EnginePlane(orbital::PlaneArgs),
    /// Control allocation (Durham §13.3): surface positions for demanded moments by pseudo-inverse, clipping, CGI, direct allocation, WLS or linear programming; the attainable moment set.
    #[command(after_help = "Examples:\n  \
        phugoid allocate examples/allocation/durham-13-40.toml --moment \"l=2.8573, m=0.4560, n=0.9058\"\n      \
            eq. 13.40: the pseudo-inverse saturates u1 and u5; clip, CGI, direct, WLS and LP beside it\n  \
        phugoid allocate examples/allocation/durham-13-40.toml --moment 4,1,-2 --method direct,wls,lp\n      \
            an unattainable demand: the point in its direction, the least l2 error, the least l1 error\n  \
        phugoid allocate examples/allocation/durham-13-40.toml --ams\n      \
            the attainable moment set: volume, facets (eq. 13.52), share each method reaches\n  \
        phugoid allocate examples/allocation/durham-13-40.toml --demands examples/allocation/demands.csv --method direct,wls --format csv\n      \
            one output row per demand row and method, streamed; bad rows report in `status`\n  \
        phugoid allocate --matrix \"[[0.8,-0.8,0.1],[0,0,-0.5]]\" --moments l,n --surfaces left,right,rudder --position-unit deg --limits \"-20..20deg\" --moment \"l=12, n=-3\"\n      \
            two moments from B per degree, limits in degrees\n  \
        phugoid allocate --aircraft aircraft/a4-skyhawk.toml --limits \"-20deg..20deg\" --position-unit deg --moment \"Cl=0.005, Cm=-0.02, Cn=0.002\"\n      \
            B from the A-4's control derivatives (rows Cl, Cm, Cn; elevator, aileron, rudder)\n  \
        phugoid allocate examples/allocation/durham-13-40.toml --rate-limits 2 --dt 0.1s --moment 0.3,0.2,0.1 --moment 0.6,0.4,0.2 --method wls\n      \
            frame-wise: each demand is a frame, surfaces move at most rate*dt from the last")]
    Allocate(allocate::AllocateArgs),
    /// Linear dynamic inversion (Durham §13.2): the law u = B1^-1 (x1dot_des - A1 x), the closed loop, the zero dynamics and the command transfer functions.
    #[command(after_help = "Examples:\n  \
        phugoid inversion aircraft/m2-f2.toml --controlled p,r\n      \
            Durham §13.2.1 (Omega = I): B1^-1, eq. 13.15, the zero dynamics (beta), beta/r_c (eq. 13.27)\n  \
        phugoid inversion aircraft/m2-f2.toml --controlled p,r --outer phi:p=0.5\n      \
            the bank-angle command of §13.2.2: p_c = 0.5 (phi_c - phi)\n  \
        phugoid inversion aircraft/m2-f2.toml --controlled p,r --bandwidth p=2,r=1 --format csv\n      \
            every matrix entry; add --write-law inv.toml to save the law for modes --law inv.toml")]
    Inversion(inversion::InversionArgs),
    /// Batch analysis: the product of --over axes (trim quantities, file keys), a table of --cases or Monte Carlo --samples, one row per condition (trim, modes, flying-qualities Levels), streamed in a fixed order, in parallel.
    #[command(after_help = "Examples:\n  \
        phugoid sweep aircraft/f16.toml --over altitude=0,10000ft --over speed=300..600ft/s:100ft/s\n      \
            8 trims of the F-16, short period, phugoid, Dutch roll, roll and spiral of each\n  \
        phugoid sweep aircraft/f16.toml --over nonlinear.x_cg_cbar=0.30,0.35 --over speed=400,500ft/s --analysis trim,modes,flying-qualities --class IV --phase CO --format csv\n      \
            c.g. x speed, with the MIL-F-8785C Level of every criterion (level_*) and overall\n  \
        phugoid sweep aircraft/f16.toml --over \"speed=130..900ft/s:10ft/s\" --jobs 2 --format jsonl\n      \
            78 conditions as JSON Lines, streamed (rows do not depend on --jobs)\n  \
        phugoid sweep aircraft/f16.toml --over speed=300..600ft/s:50ft/s --format csv --shard 2/4\n      \
            the second of 4 slices; `phugoid merge` joins the slices into the single-process output\n  \
        phugoid sweep aircraft/a4-skyhawk.toml --samples 200 --seed 7 --vary \"derivatives.Cm_alpha=normal(1,0.1)*\" --vary \"mass.weight=uniform(-5%,+5%)\" --summary\n      \
            Monte Carlo: quantiles of every output over 200 reproducible dispersions")]
    Sweep(sweep::SweepArgs),
    /// Join the shards of a `phugoid sweep --shard K/N` into the single-process output, checking that none is missing, repeated or of another sweep.
    #[command(after_help = "Examples:\n  \
        phugoid merge part-1.csv part-2.csv part-3.csv part-4.csv > sweep.csv\n      \
            the rows of 4 shards (`phugoid sweep ... --format csv --shard K/4 > part-K.csv`) in order, the header once;\n      \
            the result is byte for byte the output of the sweep run as one process")]
    Merge(merge::MergeArgs),
    /// Inertia tensor in body, stability, principal or Euler-angle axes; principal moments and the angles to the principal axes (Durham §5.4, problems 5.8-5.9).
    #[command(after_help = "Examples:\n  \
        phugoid inertia aircraft/a4-skyhawk.toml\n      \
            stability (the file's), body and principal axes: I_xp, I_yp, I_zp and the pitch angle to them\n  \
        phugoid inertia aircraft/a4-skyhawk.toml --axes principal --euler 0,3.51deg,0\n      \
            problem 5.8: principal axes turned back by epsilon about y\n  \
        phugoid inertia aircraft/f16.toml --units si --format csv\n      \
            one row per axis system: axes, roll_deg, pitch_deg, yaw_deg, ixx_kg_m2, ...\n\n\
        Conventions: products of inertia are +integral(xy dm) and enter the tensor with a minus \
        sign; I_2 = T_21 I_1 T_21^T with T_21 the passive (frame-to-frame) rotation of Durham eq. 3.1.")]
    Inertia(inertia::InertiaArgs),
    /// Rotations: 3-2-1 Euler angles, direction cosines, Euler parameters and eigenaxis-angle, composition, and the body/Euler-angle/quaternion rate relations (Durham ch. 3-4, app. C).
    #[command(after_help = "Examples:\n  \
        phugoid rotate --rotation euler:0,30deg,0\n      \
            Durham problem 3.2: 30 deg about y as T, Euler parameters and axis-angle\n  \
        phugoid rotate --rotation dcm:0.666667,0.333333,0.666667,-0.666667,0.666667,0.333333,-0.333333,-0.666667,0.666667\n      \
            problem 3.8: eigenaxis (1,-1,1)/sqrt(3), angle 60 deg\n  \
        phugoid rotate --rotation euler:0,10deg,0 --rotation euler:30deg,0,0 --format csv\n      \
            problem 3.9: T_x(30) T_y(10) composed (second after first), one CSV row\n  \
        phugoid rotate --rotation euler:-50,-50,0 --euler-rates 0,0,30\n      \
            problem 4.5: body rates p, q, r and quaternion rates of a 30 deg/s spin\n\n\
        Conventions (Durham): frame to frame and passive, {v}_2 = T_21 {v}_1 (eq. 3.1); rows of T_21 are \
        F2's axes in F1; 3-2-1 angles rotate yaw about z1, then pitch, then roll (eqs. 3.2-3.5, \
        principal values eq. 3.12); Euler parameters q0 = cos(eta/2), (q1,q2,q3) = e sin(eta/2), \
        q0 >= 0; body rates are {omega_21}_2. Bare angles are degrees, bare rates deg/s.")]
    Rotate(rotate::RotateArgs),
    /// Interpolation in 1-D and 2-D tables of aerodynamic data with the nonlinear model's own tables, and least-squares polynomial fits with residuals (Durham §6.5, problems 6.3-6.4).
    #[command(after_help = "Examples:\n  \
        phugoid table tables/durham-problem-6-3.csv --at alpha=12deg --fit polynomial:2\n      \
            problem 6.3: C_D at 12 deg by linear interpolation (0.0506) and from the least-squares quadratic\n  \
        phugoid table tables/durham-problem-6-4.csv --at alpha=8deg,mach=0.72\n      \
            problem 6.4: bilinear interpolation in alpha and Mach (0.04172)\n  \
        phugoid table aircraft/f16/CM_alpha_de.csv --at alpha=-10..45deg:5deg,de=-5deg --format csv\n      \
            Stevens & Lewis F-16 Cm(alpha, de) along alpha: de_deg, alpha_deg, value, outside\n  \
        phugoid table aircraft/f16/damp_3rdEd_Morelli_corrected.csv --at alpha=50deg\n      \
            the nine damping derivatives (named rows) beyond the last breakpoint: extrapolated, with a warning\n  \
        phugoid table tables/durham-problem-6-3.csv --fit polynomial:3 --format json\n      \
            coefficients c0..c3, residual at each breakpoint, RMS and largest residual\n\n\
        Layouts (docs/output.md): 1-D `alpha_deg,CD,...` with one row per breakpoint; a grid \
        `ROW\\COLUMN,c1,c2,...` whose rows start with a row breakpoint (2-D, f(row, column)) or \
        a name (each named row a 1-D table over the column breakpoints). Headers are name_unit \
        (alpha_deg); bare numbers in --at are in that unit. Outside the breakpoints --edge linear \
        (default) extends the end cell, as the F-16 model does.")]
    Table(table::TableArgs),
    /// Write a commented starter aircraft file that loads as it is.
    #[command(after_help = "Examples:\n  \
        phugoid init my-aircraft.toml && phugoid linearize my-aircraft.toml\n      \
            a light airplane with illustrative numbers; replace them with your data\n  \
        phugoid init - > my-aircraft.toml\n      \
            the same file on stdout\n\n\
        Every key: docs/aircraft-format.md; editor completion: docs/aircraft.schema.json")]
    Init(InitArgs),
    /// Shell completion script (bash, zsh, fish, powershell, elvish) on stdout.
    #[command(after_help = "Examples:\n  \
        phugoid completions bash > ~/.local/share/bash-completion/completions/phugoid\n  \
        phugoid completions zsh > ~/.zfunc/_phugoid      (with fpath+=~/.zfunc in .zshrc)\n  \
        phugoid completions fish > ~/.config/fish/completions/phugoid.fish\n  \
        phugoid completions powershell >> $PROFILE")]
    Completions(CompletionsArgs),
    /// Man page (roff) generated from this command-line definition.
    #[command(after_help = "Examples:\n  \
        phugoid man | man -l -\n      \
            read phugoid(1) now\n  \
        phugoid man --out-dir ~/.local/share/man/man1\n      \
            install phugoid.1 and phugoid-SUBCOMMAND.1 pages")]
    Man(ManArgs),
}

/// Options shared by every command that reads an aircraft file.
#[derive(Args)]
pub struct ModelArgs {
    /// Aircraft definition (TOML), e.g. aircraft/a4-skyhawk.toml.
    pub file: PathBuf,
    /// State variables: (u, alpha, q, theta)/(beta, p, r, phi) or (u, w, q, theta)/(v, p, r, phi)
    /// [default: alpha-beta]. Derivative models only.
    #[arg(long, value_parser = choice::<StateSet>(), ignore_case = true)]
    pub states: Option<StateSet>,
    /// Axis system of the output model: derivative models through the reference angle of
    /// attack, `reference.alpha_deg` [default: stability]; trimmed models through the trim's
    /// angle of attack, in straight wings-level flight [default: body].
    #[arg(long, value_parser = choice::<Axes>(), ignore_case = true)]
    pub axes: Option<Axes>,
    /// Output units for lengths and speeds; default: the aircraft file's unit system.
    #[arg(long, value_parser = choice::<UnitSystem>(), ignore_case = true)]
    pub units: Option<UnitSystem>,
    #[command(flatten)]
    pub trim: TrimOption,
    #[command(flatten)]
    pub law: LawArgs,
    /// Output format.
    #[arg(long, value_parser = choice::<Format>(), ignore_case = true, default_value = "table")]
    pub format: Format,
}

/// The control laws closed around the models before the analysis (Durham ch. 12), in
/// the order given: `--law` first (inner loops first), then the inline `--feedback` and
/// `--actuator` as one more law.
#[derive(Args, Default)]
pub struct LawArgs {
    /// Close a control law before the analysis: NAME (a [control_law.NAME] of the aircraft
    /// file), FILE (every law of a law file, in file order) or FILE#NAME. Repeatable,
    /// applied in order, inner loops first. E.g. --law pitch_damper on
    /// aircraft/a4-skyhawk.toml.
    #[arg(long, value_name = "NAME|FILE")]
    pub law: Vec<String>,
    /// Close a feedback loop before the analysis, in Durham's convention u = K y + r
    /// (positive feedback): INPUT = GAIN*OUTPUT [* FILTER] (± more terms); filters
    /// washout(T), lag(T), lead_lag(T1,T2), pi(T), integral, second_order(WN,ZETA),
    /// notch(WN,ZZ,ZP), delay(T[,ORDER]), tf([NUM],[DEN]). Repeatable. E.g. the A-4 pitch
    /// damper: --feedback "elevator = 0.222*q".
    #[arg(long, value_name = "LAW", allow_hyphen_values = true)]
    pub feedback: Vec<String>,
    /// A first-order actuator 1/(T s + 1) on an input, INPUT=T (model time unit), with
    /// optional limits ,min=LO,max=HI,rate=R (rad and rad/s unless a unit is given; applied
    /// by closed-loop time responses and `simulate`), e.g. elevator=0.05s or
    /// "elevator=0.05s,min=-25deg,max=15deg,rate=60deg/s". Repeatable.
    #[arg(long, value_name = "INPUT=T")]
    pub actuator: Vec<String>,
}

/// `--trim "FLAGS"`: analyse a trimmed, numerically linearized condition of the aircraft's
/// nonlinear model (a `[nonlinear]` model, or Durham's derivatives used as a global model).
#[derive(Args)]
pub struct TrimOption {
    /// Trim the nonlinear model first and analyse its numerical linearization; the value is
    /// the flags of `phugoid trim` for one flight condition, quoted, e.g.
    /// --trim "--speed 502ft/s --altitude 10000ft --bank 30deg". Without it, a file that holds
    /// only a nonlinear model is trimmed in level flight at its reference condition.
    #[arg(long, value_name = "TRIM FLAGS", allow_hyphen_values = true)]
    pub trim: Option<String>,
}

/// The flags of `phugoid trim`, parsed from the value of `--trim`.
#[derive(Parser)]
#[command(name = "--trim", disable_help_flag = true)]
struct TrimFlags {
    #[command(flatten)]
    args: TrimArgs,
}

/// Flags of `phugoid trim` that are not part of a trim condition (they belong to the
/// command that analyses the trim).
const NOT_CONDITIONS: [&str; 5] = ["format", "units", "linearize", "modes", "full_model"];

impl TrimOption {
    /// The aircraft, with the `--set` overrides given inside `--trim`, and the trim request.
    pub fn load(&self, file: &std::path::Path) -> Result<(Aircraft, Option<TrimRequest>), Failure> {
        let (name, text) = output::read_input(file)?;
        self.load_text(file, &name, &text)
    }

    /// [`TrimOption::load`] of a file already read (`name` as shown in messages).
    pub fn load_text(
        &self,
        file: &std::path::Path,
        name: &str,
        text: &str,
    ) -> Result<(Aircraft, Option<TrimRequest>), Failure> {
        let Some(flags) = self.flags(file)? else {
            return Ok((parse_aircraft(name, text, &[])?, None));
        };
        let aircraft = parse_aircraft(name, text, &trim::overrides(&flags.set)?)?;
        Ok((aircraft, Some(flags.request())))
    }

    /// The flags of `phugoid trim` given in `--trim`, if any.
    pub fn flags(&self, file: &std::path::Path) -> Result<Option<TrimArgs>, Failure> {
        let Some(text) = &self.trim else {
            return Ok(None);
        };
        let words = std::iter::once("--trim".to_string())
            .chain(std::iter::once(file.display().to_string()))
            .chain(text.split_whitespace().map(str::to_string));
        let matches = TrimFlags::command()
            .try_get_matches_from(words)
            .map_err(|e| Failure::input(format!("--trim \"{text}\": {}", e.kind())))?;
        for id in NOT_CONDITIONS {
            if matches.value_source(id) == Some(clap::parser::ValueSource::CommandLine) {
                return Err(Failure::input(format!(
                    "--trim \"{text}\": --{} is not part of a trim condition; give it to the \
                     command itself",
                    id.replace('_', "-")
                )));
            }
        }
        let flags = TrimFlags::from_arg_matches(&matches)
            .map_err(|e| Failure::input(format!("--trim \"{text}\": {e}")))?;
        Ok(Some(flags.args))
    }
}

/// clap value parser of a library [`Choice`]: its names, with their help, as the possible
/// values.
pub fn choice<T: Choice + Clone + Send + Sync>() -> impl clap::builder::TypedValueParser<Value = T>
{
    use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
    PossibleValuesParser::new(
        T::ALL
            .iter()
            .map(|v| PossibleValue::new(v.name()).help(v.help().trim())),
    )
    .map(|name| T::from_name(&name).expect("one of the possible values"))
}

/// clap value parser of one quantity in the grammar of [`phugoid::units`] (`502ft/s`,
/// `-3deg`); the dimension is checked when the value is used.
pub fn quantity(text: &str) -> Result<Quantity, String> {
    Quantity::parse(text).map_err(|e| e.to_string())
}

/// clap value parser of a finite number (NaN and infinities are refused).
pub fn finite(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(format!("`{text}` is not a finite number")),
        Err(_) => Err(format!("`{text}` is not a number")),
    }
}

/// A time (or frequency) of a model whose time unit is `time_unit`: a bare number is in that
/// unit; a number with a unit (`60s`, `0.5Hz`) needs a dimensional model (time in s).
pub fn model_time(
    q: &Quantity,
    what: &str,
    time_unit: &str,
    dimension: Dimension,
) -> Result<f64, Failure> {
    if q.has_unit() && time_unit != "s" {
        return Err(Failure::input(format!(
            "{what}: the model's time is non-dimensional ({time_unit}): give a bare number"
        )));
    }
    q.to_si(dimension, UnitSystem::Si)
        .map_err(|e| Failure::input(format!("{what}: {e}")))
}

/// clap value parser of a list or range of quantities (`130..900ft/s:10`, `0ft,5000ft`).
pub fn value_list(text: &str) -> Result<ValueList, String> {
    ValueList::parse(text).map_err(|e| e.to_string())
}

/// An error reported at the CLI edge, with its exit code.
#[derive(Debug)]
pub struct Failure {
    /// Exit code: 1 analysis, 2 input.
    pub code: i32,
    /// The message, without the `error: ` prefix.
    pub message: String,
    /// Data computed before the failure (e.g. the conditions of a sweep that trimmed),
    /// written to the output before the error is reported.
    pub partial: Option<String>,
}

impl Failure {
    pub fn input(e: impl std::fmt::Display) -> Self {
        Failure {
            code: EXIT_INPUT,
            message: e.to_string(),
            partial: None,
        }
    }
    pub fn analysis(e: impl std::fmt::Display) -> Self {
        Failure {
            code: EXIT_ANALYSIS,
            message: e.to_string(),
            partial: None,
        }
    }
    /// The same failure, with the data computed before it.
    pub fn with_partial(mut self, data: String) -> Self {
        self.partial = Some(data);
        self
    }
    /// A library error, with the exit code of its kind (input 2, analysis 1).
    pub fn of<E: Classify + std::fmt::Display>(e: E) -> Self {
        match e.kind() {
            ErrorKind::Input => Failure::input(e),
            ErrorKind::Analysis => Failure::analysis(e),
        }
    }
}

/// Parse arguments, run, and return the process exit code.
pub fn run() -> i32 {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() { EXIT_INPUT } else { 0 };
        }
    };
    let mut streamed = false;
    let result = match cli.command {
        Command::Allocate(args) => match allocate::run(&args, cli.output_file.as_deref()) {
            Ok(Some(data)) => Ok(data),
            Ok(None) => {
                streamed = true;
                Ok(String::new())
            }
            Err(f) => {
                streamed = args.demands.is_some();
                Err(f)
            }
        },
        Command::Sweep(args) => match sweep::run(&args, cli.output_file.as_deref()) {
            Ok(Some(data)) => Ok(data),
            Ok(None) => {
                streamed = true;
                Ok(String::new())
            }
            Err(f) => Err(f),
        },
        Command::Merge(args) => {
            streamed = true;
            merge::merge(&args, cli.output_file.as_deref()).map(|()| String::new())
        }
        Command::Linearize(args) => linearize::run(&args),
        Command::Modes(args) => modes::run(&args),
        Command::FlyingQualities(args) => flying_qualities::run(&args),
        Command::EquivalentSystem(args) => equivalent_system::run(&args),
        Command::Transfer(args) => transfer::run(&args),
        Command::RootLocus(args) => root_locus::run(&args),
        Command::Design(args) => design::run(&args),
        Command::Inversion(args) => inversion::run(&args),
        Command::Orbital(args) => orbital::run_orbital(&args),
        Command::OrbitalSweep(args) => orbital::run_sweep(&args),
        Command::EnginePlane(args) => orbital::run_plane(&args),
        Command::Trim(args) => trim::run(&args),
        Command::Simulate(args) => simulate::run(&args),
        Command::Inertia(args) => inertia::run(&args),
        Command::Rotate(args) => rotate::run(&args),
        Command::Table(args) => table::run(&args),
        Command::Init(args) => init::run(&args),
        Command::Completions(args) => completions::run(&args),
        Command::Man(args) => man::run(&args),
    };
    let (data, failure) = match result {
        Ok(data) => (Some(data), None),
        Err(mut f) => (f.partial.take(), Some(f)),
    };
    let written = match (data, &cli.output_file) {
        _ if streamed => Ok(()),
        (Some(data), Some(path)) => output::write_file(path, data.as_bytes(), true),
        (Some(data), None) => output::write_stdout(&data),
        (None, _) => Ok(()),
    };
    match (written, failure) {
        (Err(f), _) | (Ok(()), Some(f)) => {
            eprintln!("error: {}", f.message);
            f.code
        }
        (Ok(()), None) => 0,
    }
}

/// CSV holds one table: which of the optional detail groups (`tables[1..]`) was asked for,
/// if any; `flags` names the options for the message when more than one was.
pub fn single_detail(
    tables: &[Vec<report::DataTable>],
    flags: &str,
) -> Result<Option<usize>, Failure> {
    let asked: Vec<usize> = (1..tables.len())
        .filter(|&i| !tables[i].is_empty())
        .collect();
    match asked.as_slice() {
        [] => Ok(None),
        [one] => Ok(Some(*one)),
        _ => Err(Failure::input(format!(
            "--format csv writes one table: choose one of {flags}"
        ))),
    }
}

/// One CSV table from the per-model tables of one kind, which must share their columns.
pub fn stack_tables(group: &[report::DataTable]) -> Result<report::DataTable, Failure> {
    let (first, rest) = group
        .split_first()
        .ok_or_else(|| Failure::input("nothing to write"))?;
    let mut flat = first.clone();
    for t in rest {
        if t.columns != flat.columns {
            return Err(Failure::input(
                "the models have different columns: choose one with --model-name for CSV",
            ));
        }
        flat.rows.extend(t.rows.iter().cloned());
    }
    Ok(flat)
}

/// Load an aircraft file (`-`: stdin), with `--set` overrides, printing its load-time
/// warnings on stderr.
pub fn load_aircraft(
    path: &std::path::Path,
    overrides: &[(String, String)],
) -> Result<Aircraft, Failure> {
    let (name, text) = output::read_input(path)?;
    parse_aircraft(&name, &text, overrides)
}

/// [`load_aircraft`] of a file already read.
fn parse_aircraft(
    name: &str,
    text: &str,
    overrides: &[(String, String)],
) -> Result<Aircraft, Failure> {
    let aircraft =
        aircraft::parse_with_overrides(name, text, overrides, "--set").map_err(Failure::of)?;
    for w in &aircraft.warnings {
        eprintln!("warning: {w}");
    }
    Ok(aircraft)
}

/// The aircraft and the linear models requested by the common options, printing the
/// load-time warnings and the notes on stderr.
pub fn load_models(args: &ModelArgs, form: Form) -> Result<(Aircraft, PreparedModels), Failure> {
    let (aircraft, trim) = args.trim.load(&args.file)?;
    let opts = ModelOptions {
        states: args.states.unwrap_or(StateSet::AlphaBeta),
        axes: args.axes.unwrap_or(Axes::Stability),
        form,
        units: args.units,
        trim,
    };
    let mut prepared = prepare_models(&aircraft, &opts).map_err(condition_failure)?;
    let units = args.units.unwrap_or(aircraft.units);
    if args.axes == Some(Axes::Stability) {
        prepared = prepared
            .in_stability_axes(units)
            .map_err(condition_failure)?;
    }
    for n in &prepared.notes {
        eprintln!("note: {}", n.describe(units));
    }
    if prepared.trim.is_some() && args.states.is_some() {
        eprintln!(
            "note: --states applies to derivative models; the trimmed model's states are \
             (u, alpha, q, theta)/(beta, p, r, phi)"
        );
    }
    print_trim_warnings(&prepared);
    let prepared = with_feedback(&args.law, &args.file, &aircraft, prepared, units)?;
    Ok((aircraft, prepared))
}

/// The models named `name` (`--model-name`), all of them without it; refused when none has the
/// name.
pub fn named_models(
    mut models: Vec<phugoid::state_space::StateSpace>,
    name: Option<&str>,
) -> Result<Vec<phugoid::state_space::StateSpace>, Failure> {
    if let Some(name) = name {
        models.retain(|m| m.name == name);
        if models.is_empty() {
            return Err(Failure::input(format!(
                "no model named {name:?} in the file"
            )));
        }
    }
    Ok(models)
}

/// The laws of `laws` (the `--law`, `--feedback` and `--actuator` flags) closed around
/// the models, in order (`file`: the aircraft file, for `--law NAME`; `units`: the unit
/// system the models are in).
pub fn with_feedback(
    laws: &LawArgs,
    file: &std::path::Path,
    aircraft: &Aircraft,
    mut prepared: PreparedModels,
    units: UnitSystem,
) -> Result<PreparedModels, Failure> {
    let sequence = law_sequence(laws, file)?;
    if sequence.is_empty() {
        return Ok(prepared);
    }
    let ctx = prepared.output_context(aircraft, units, None, None);
    for (label, law) in &sequence {
        let label = if label.is_empty() {
            String::new()
        } else {
            format!("{label}: ")
        };
        prepared.models = phugoid::control::close_loops(&prepared.models, law, &ctx)
            .map_err(|e| Failure::input(format!("{label}{e}")))?;
        prepared.actuators.extend(law.actuators.iter().cloned());
        eprintln!("note: {label}{law}");
    }
    Ok(prepared)
}

/// The laws of `laws` in the order they are closed, each with a label for messages (empty
/// for the inline law): the `--actuator`s first, at the surfaces and so inside every loop,
/// then the `--law`s (inner loops first), then the inline `--feedback`. Without `--law`, the
/// actuators and the feedback are one inline law (the same closed loop). A law's actuator
/// or interconnect on an input an earlier law feeds would act on that law's reference,
/// outside its loops: refused.
pub fn law_sequence(
    laws: &LawArgs,
    file: &std::path::Path,
) -> Result<Vec<(String, phugoid::control::Law)>, Failure> {
    use phugoid::control;
    let mut sequence: Vec<(String, control::Law)> = Vec::new();
    let mut actuators = control::Law::default();
    for text in &laws.actuator {
        actuators
            .actuators
            .push(control::parse_actuator(text).map_err(Failure::of)?);
    }
    if !laws.law.is_empty() && !actuators.is_empty() {
        sequence.push(("--actuator".to_string(), std::mem::take(&mut actuators)));
    }
    for spec in &laws.law {
        for named in resolve_law(spec, file)? {
            let mut label = format!("law `{}`", named.name);
            if let Some(d) = &named.description {
                label.push_str(&format!(" ({d})"));
            }
            if named.negative_convention {
                label.push_str(", written u = -K y + r: gains negated");
            }
            sequence.push((label, named.law));
        }
    }
    let mut inline = control::Law::default();
    for text in &laws.feedback {
        inline
            .feedback
            .extend(control::parse_feedback(text).map_err(Failure::of)?);
    }
    inline.actuators = actuators.actuators;
    if !inline.is_empty() {
        sequence.push((String::new(), inline));
    }
    for k in 1..sequence.len() {
        let earlier: Vec<control::Law> = sequence[..k].iter().map(|(_, l)| l.clone()).collect();
        let (label, law) = &sequence[k];
        if let Some((what, input)) = law.outside_of(&earlier) {
            let label = if label.is_empty() {
                "--feedback"
            } else {
                label
            };
            return Err(Failure::input(format!(
                "{label} puts an {what} on `{input}`, which an earlier law already feeds: closed \
                 after that law it would act on its reference, outside its loops; give the \
                 {what} in the same law as the loops it belongs to (an --actuator is always \
                 closed first, at the surface)"
            )));
        }
    }
    Ok(sequence)
}

/// The laws `--law SPEC` names: a law of the aircraft file, every law of a law file, or
/// one law of a law file (`FILE#NAME`).
fn resolve_law(
    spec: &str,
    aircraft_file: &std::path::Path,
) -> Result<Vec<phugoid::control::NamedLaw>, Failure> {
    use phugoid::control::laws_in_file;
    let (path, name) = match spec.rsplit_once('#') {
        Some((p, n)) => (std::path::PathBuf::from(p), Some(n)),
        None if std::path::Path::new(spec).is_file() => (std::path::PathBuf::from(spec), None),
        None => (aircraft_file.to_path_buf(), Some(spec)),
    };
    let laws = laws_in_file(&path).map_err(Failure::of)?;
    let Some(name) = name else {
        if laws.is_empty() {
            return Err(Failure::input(format!(
                "--law {spec}: {} has no [control_law.NAME] table",
                path.display()
            )));
        }
        return Ok(laws);
    };
    match laws.iter().find(|l| l.name == name) {
        Some(l) => Ok(vec![l.clone()]),
        None => {
            let known: Vec<&str> = laws.iter().map(|l| l.name.as_str()).collect();
            let mut msg = format!(
                "--law {spec}: {} has no control law `{name}`",
                path.display()
            );
            if known.is_empty() {
                msg.push_str(" (it defines none; a law file's path also works)");
            } else {
                msg.push_str(&format!(" (laws: {})", known.join(", ")));
                if let Some(s) = phugoid::suggest::did_you_mean(name, &known) {
                    msg.push_str(&format!("; did you mean `{s}`?"));
                }
            }
            Err(Failure::input(msg))
        }
    }
}

/// Add the geared inputs of `--combine NAME=EXPR` to every model that has all their terms.
pub fn apply_combinations(
    models: &mut [phugoid::state_space::StateSpace],
    combine: &[String],
) -> Result<(), Failure> {
    for text in combine {
        let (name, terms) = phugoid::transfer::parse_combination(text).map_err(Failure::of)?;
        let mut used = false;
        for m in models.iter_mut() {
            if terms
                .iter()
                .all(|(t, _)| m.inputs.iter().any(|s| &s.name == t))
            {
                *m = phugoid::transfer::with_combined_input(m, &name, &terms)
                    .map_err(Failure::of)?;
                used = true;
            }
        }
        if !used {
            return Err(Failure::input(format!(
                "--combine {text:?}: no model has all these inputs"
            )));
        }
    }
    Ok(())
}

/// The domain warnings of the trim the models were linearized at, on stderr.
pub fn print_trim_warnings(prepared: &PreparedModels) {
    for w in prepared.trim.iter().flat_map(|t| &t.warnings) {
        eprintln!("warning: {w}");
    }
}

/// A [`ConditionError`] as a failure, with the flags that would remedy it where they exist.
pub fn condition_failure(e: ConditionError) -> Failure {
    let hint = match &e {
        ConditionError::NoTrimCondition => {
            "; e.g. --trim \"--speed 502ft/s --altitude 0ft\" (the flags of `phugoid trim`)"
        }
        ConditionError::NotSingle(_) => " (sweeps: `phugoid trim`)",
        _ => "",
    };
    let mut f = Failure::of(e);
    f.message.push_str(hint);
    f
}

/// One-line description of the flight condition, in the output units.
pub fn flight_condition_line(aircraft: &Aircraft, units: UnitSystem) -> String {
    match &aircraft.model {
        Model::StateSpace(m) if m.is_empty() => {
            format!(
                "{} (nonlinear model, trimmed and linearized)",
                aircraft.name
            )
        }
        Model::StateSpace(_) => format!("{} (state-space model as given)", aircraft.name),
        Model::Derivatives(ac) => {
            let r = &ac.reference;
            format!(
                "{}: Mach {:.3}, h = {:.0} {}, V = {:.1} {}, rho = {:.5e} {}, gamma = {:.2} deg",
                aircraft.name,
                r.mach,
                units.value_from_si(r.altitude_m, Dimension::Length),
                units.symbol(Dimension::Length),
                units.value_from_si(r.airspeed_m_s, Dimension::Speed),
                units.symbol(Dimension::Speed),
                units.value_from_si(r.density_kg_m3, Dimension::Density),
                units.symbol(Dimension::Density),
                r.gamma_rad.to_degrees()
            )
        }
    }
}
