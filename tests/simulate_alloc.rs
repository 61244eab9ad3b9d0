//! A step of the 6-DOF integration allocates nothing: with a counting global allocator, a
//! run of 2000 steps allocates exactly as often as a run of 1000 (the work arrays are
//! allocated once per run), for both integrators and every Earth model. Only the test's own
//! thread is counted: the harness's main thread may allocate meanwhile (it did once, on a
//! loaded machine).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use phugoid::aircraft;
use phugoid::simulate::integrate::{Dopri5Options, Integrator, Rk4Options, integrate};
use phugoid::simulate::{Atmosphere, EarthModel, Ellipsoid, Flat, RigidBodySystem, Sphere, Wind};

struct Counting;
thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // `try_with`: the thread-local may be gone while a thread shuts down.
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn integration_steps_do_not_allocate() {
    let p =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("aircraft/nesc/brick-damped.toml");
    let rb = aircraft::load(&p).unwrap().rigid_body.unwrap();
    let air = Atmosphere::Ussa1976;
    for earth in [
        EarthModel::Flat(Flat::default()),
        EarthModel::Sphere(Sphere::default()),
        EarthModel::Wgs84(Ellipsoid::WGS84),
    ] {
        let wind = Wind::steady([0.0, 6.0, 0.0]);
        let sys = RigidBodySystem::new(&rb.vehicle, earth, &air, wind, &[], Some(0.0)).unwrap();
        let x0 = sys.initial_state(rb.initial.as_ref().unwrap()).unwrap();
        for integrator in [
            Integrator::Rk4(Rk4Options {
                step_s: 0.002,
                ..Default::default()
            }),
            Integrator::Dopri5(Dopri5Options {
                rtol: 1e-13,
                atol: 1e-13,
                max_step_s: Some(0.002),
                ..Default::default()
            }),
        ] {
            let count = |duration: f64| {
                let before = allocations();
                let r =
                    integrate(&sys, &integrator, 0.0, &x0, duration, duration, |_, _| {}).unwrap();
                (allocations() - before, r.stats.steps)
            };
            count(0.1); // warm-up: one-time statics such as the atmosphere's layer table
            let (a1, s1) = count(1.0);
            let (a2, s2) = count(2.0);
            assert!(s2 >= 2 * s1 - 2 && s1 >= 450, "{s1} {s2}");
            assert_eq!(
                a1,
                a2,
                "{} {integrator:?}: allocations grow with the number of steps",
                earth.name()
            );
        }
    }
}

#[test]
fn closed_loop_steps_do_not_allocate() {
    // The A-4 with a pitch damper through a washout and a rate- and position-limited
    // actuator, and an elevator step: the law's states, measurements and commands live on
    // the stack.
    use phugoid::control::{Actuator, ActuatorLimits, Feedback, Filter, Law};
    use phugoid::simulate::nonlinear::{NonlinearVehicle, flat_earth_start};
    use phugoid::simulate::{ClosedLoopSystem, ControlSchedule, InputSignal, NonlinearLaw, Shape};
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("aircraft/a4-skyhawk.toml");
    let m = aircraft::load(&p).unwrap().nonlinear.unwrap();
    let r = m.reference.as_ref().unwrap();
    let t = phugoid::trim::trim(
        &m,
        &phugoid::trim::TrimSpec::level(r.airspeed_m_s, r.altitude_m),
    )
    .unwrap();
    let law = Law {
        feedback: vec![
            Feedback {
                input: "elevator".into(),
                output: "q".into(),
                gain: 0.222,
                filter: Some(Filter::washout(1.0)),
            },
            // The load factor needs the loads at the deflections: a second evaluation of
            // the commands, still on the stack.
            Feedback {
                input: "elevator".into(),
                output: "nz".into(),
                gain: 0.01,
                filter: None,
            },
        ],
        actuators: vec![Actuator {
            input: "elevator".into(),
            time_constant: 0.05,
            limits: ActuatorLimits {
                position: Some((-0.2, 0.2)),
                rate: Some(0.5),
            },
        }],
        interconnects: vec![],
    };
    let names: Vec<String> = m.controls.iter().map(|c| c.name.clone()).collect();
    let mut nl = NonlinearLaw::new(&[law], &names, phugoid::units::UnitSystem::Si).unwrap();
    let v = NonlinearVehicle::new(&m);
    let (ic, o) = flat_earth_start(&m, &t.state).unwrap();
    let mut schedule = ControlSchedule::constant(&t.controls);
    schedule.signals.push(InputSignal {
        control: m.control_by_name("elevator").unwrap(),
        amplitude: 0.3,
        start_s: 0.0,
        shape: Shape::Step,
    });
    let body = |piece: f64| {
        RigidBodySystem::with_schedule(&v, o.earth, &o.atmosphere, o.wind, &schedule, piece, None)
            .unwrap()
    };
    let b = body(1.0);
    let mut x0 = b.initial_state(&ic).unwrap();
    let mut dx = vec![0.0; x0.len()];
    let loads = b
        .derivative_and_loads(0.0, &x0, &t.controls, &mut dx)
        .unwrap();
    nl.set_reference(
        &b.kinematics(0.0, &x0).unwrap(),
        &loads,
        0.0,
        b.mass().mass_kg,
    );
    x0.extend(nl.initial_states(&t.controls));
    let sys = ClosedLoopSystem::new(body(1.0), Some(&nl), &t.controls);
    for integrator in [
        Integrator::Rk4(Rk4Options {
            step_s: 0.002,
            ..Default::default()
        }),
        Integrator::Dopri5(Dopri5Options {
            max_step_s: Some(0.002),
            ..Default::default()
        }),
    ] {
        let count = |duration: f64| {
            let before = allocations();
            let r = integrate(&sys, &integrator, 0.0, &x0, duration, duration, |_, _| {}).unwrap();
            (allocations() - before, r.stats.steps)
        };
        count(0.1);
        let (a1, s1) = count(1.0);
        let (a2, s2) = count(2.0);
        // The second run has at least 450 more steps (the first second holds the step's
        // transient and its position stop).
        assert!(s2 >= s1 + 450 && s1 >= 450, "{s1} {s2}");
        assert_eq!(
            a1, a2,
            "{integrator:?}: closed-loop allocations grow with the steps"
        );
    }
}
