//! The generated registry: `MODELS` is the IR folder's models with a model
//! type, each model's rotor table is its airframe file's, and `AnyModel`
//! (by name, over slices) computes what the typed model computes, with
//! errors that name the model, the parameter or the argument.

use drone_dynamics::{
    AnyModel, Attitude, BatchError, CallError, Model, ModelError, Multirotor, ParameterSet,
    Rotorcraft, SliceModel, TypeVisitor, visit_model_type,
};
use dronegen_tests::oracle::multirotor::RotorTable;

/// The IR files of the folder, parsed by the emitter's validator.
fn ir_files() -> Vec<dronegen_emit::Ir> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../generated/ir");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    files.sort();
    files
        .iter()
        .map(|p| {
            let name = format!("generated/ir/{}", p.file_name().unwrap().to_str().unwrap());
            dronegen_emit::parse(&std::fs::read_to_string(p).unwrap(), &name).unwrap()
        })
        .collect()
}

#[test]
fn the_models_are_the_ir_files_with_a_model_type() {
    let expected: Vec<String> = ir_files()
        .iter()
        .filter(|ir| ir.kind().kind.has_dynamics())
        .map(|ir| ir.model().to_owned())
        .collect();
    assert_eq!(drone_dynamics::MODELS.to_vec(), expected);
    for name in drone_dynamics::MODELS {
        let model = AnyModel::new(name, &[]).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(model.name(), name);
    }
}

/// Each rotor-speed model's table against its airframe file (the file the
/// derivation reads, parsed here by the oracle's reader): PX4 motors, axes,
/// turning directions, and the positions at the default parameters.
struct TableAgainstFile;

impl TypeVisitor for TableAgainstFile {
    type Output = ();
    fn visit<M: Model>(self) {}
    fn visit_multirotor<const NX: usize, const NU: usize, M: Multirotor<NX, NU>>(self) {
        let file = RotorTable::<NU>::load(M::AIRFRAME);
        let params = M::Params::default();
        let airframe = file.airframe(&params);
        let values: Vec<f64> = <M::Params as ParameterSet>::NAMES
            .iter()
            .map(|n| params.get(n).unwrap())
            .collect();
        assert_eq!(
            M::PX4_MOTOR.map(|m| m as usize),
            file.px4_motors(),
            "{}",
            M::NAME
        );
        for (k, (row, rotor)) in M::ROTORS.iter().zip(&airframe.rotors).enumerate() {
            let at = format!("{} rotor {}", M::NAME, k + 1);
            assert_eq!(row.axis, rotor.axis, "{at}: axis");
            assert_eq!(f64::from(row.turning), rotor.turning, "{at}: turning");
            let position = row.position(&values);
            for axis in 0..3 {
                assert!(
                    (position[axis] - rotor.position[axis]).abs() <= 1e-15,
                    "{at}: position {position:?} vs the file's {:?}",
                    rotor.position
                );
            }
        }
        // The Euler twin flies the same airframe with the same table.
        assert_eq!(<M::Euler as Rotorcraft>::AIRFRAME, M::AIRFRAME);
        assert_eq!(<M::Euler as Rotorcraft>::ROTORS, M::ROTORS);
    }
}

#[test]
fn every_rotor_table_is_its_airframe_file() {
    let mut seen = 0;
    for name in drone_dynamics::MODELS {
        visit_model_type(name, TableAgainstFile).expect("a registered name");
        seen += 1;
    }
    assert!(seen > 0);
    assert!(visit_model_type("no_such_model", TableAgainstFile).is_none());
}

/// `AnyModel`'s slice calls against the typed model of the same name, bit
/// for bit, at a point of the model's sampling ranges.
struct SlicesAgainstTyped(AnyModel);

impl TypeVisitor for SlicesAgainstTyped {
    type Output = ();
    fn visit<M: Model>(self) {
        let any = self.0;
        let typed = M::new(M::Params::default()).unwrap();
        let mut x = M::REST;
        for (i, v) in x.as_mut().iter_mut().enumerate() {
            // a small tilt and motion, the attitude kept valid
            if !M::ATTITUDE_ENTRIES.contains(&i) {
                *v += 0.1 * (i as f64 + 1.0);
            }
        }
        let mut u = <M::Input as drone_dynamics::Array>::ZERO;
        for (i, v) in u.as_mut().iter_mut().enumerate() {
            *v = 40.0 + i as f64;
        }
        let (nx, nu) = (M::STATE_LEN, M::INPUT_LEN);
        let mut f = vec![0.0; nx];
        any.dynamics(x.as_ref(), u.as_ref(), &mut f).unwrap();
        assert_eq!(f, typed.dynamics(&x, &u).as_ref(), "{}", M::NAME);
        let (mut a, mut b) = (vec![0.0; nx * nx], vec![0.0; nx * nu]);
        any.dynamics_and_jacobians(x.as_ref(), u.as_ref(), &mut f, &mut a, &mut b)
            .unwrap();
        let (tf, ta, tb) = typed.dynamics_and_jacobians(&x, &u);
        assert_eq!(
            (&f[..], &a[..], &b[..]),
            (tf.as_ref(), ta.as_ref(), tb.as_ref())
        );
        let (mut g, mut x_next) = (vec![0.0; nx * nu], vec![0.0; nx]);
        any.step_and_jacobians(x.as_ref(), u.as_ref(), 0.01, &mut x_next, &mut a, &mut g)
            .unwrap();
        let (sx, sf, sg) = typed.step_and_jacobians(&x, &u, 0.01);
        assert_eq!(
            (&x_next[..], &a[..], &g[..]),
            (sx.as_ref(), sf.as_ref(), sg.as_ref())
        );
        // a batch of three states, each the per-call result
        let xs: Vec<f64> = (0..3).flat_map(|_| x.as_ref().to_vec()).collect();
        let us: Vec<f64> = (0..3).flat_map(|_| u.as_ref().to_vec()).collect();
        let mut out = vec![0.0; 3 * nx];
        assert_eq!(any.dynamics_batch(&xs, &us, &mut out), Ok(3));
        for chunk in out.chunks(nx) {
            assert_eq!(chunk, tf.as_ref());
        }
        let mut next = vec![0.0; 3 * nx];
        assert_eq!(any.step_batch(&xs, &us, 0.01, &mut next), Ok(3));
        let step = typed.step(&x, &u, 0.01);
        for chunk in next.chunks(nx) {
            assert_eq!(chunk, step.as_ref());
        }
        let error = any.step_batch(&xs, &us, 0.0, &mut next).unwrap_err();
        assert!(matches!(error, BatchError::StepLength(_)), "{error:?}");
        // wrong lengths name the argument and both lengths
        let error = any
            .dynamics(&x.as_ref()[1..], u.as_ref(), &mut f)
            .unwrap_err();
        assert_eq!(
            error.to_string(),
            format!(
                "model `{}`: `x` has {} values, expected {nx}",
                M::NAME,
                nx - 1
            )
        );
        let error = any
            .jacobians(x.as_ref(), u.as_ref(), &mut a, &mut b[1..])
            .unwrap_err();
        assert_eq!((error.argument, error.got), ("B", nx * nu - 1));
        assert!(any.step(x.as_ref(), u.as_ref(), -1.0, &mut x_next).is_err());
    }
}

#[test]
fn any_model_computes_what_the_typed_model_computes() {
    for name in drone_dynamics::MODELS {
        let any = AnyModel::new(name, &[]).unwrap();
        visit_model_type(name, SlicesAgainstTyped(any)).unwrap();
    }
}

#[test]
fn any_model_errors_name_the_model_and_the_parameter() {
    let unknown = AnyModel::new("hexa", &[]).unwrap_err();
    assert!(matches!(
        unknown,
        ModelError::UnknownModel { name: "hexa", .. }
    ));
    assert!(unknown.to_string().contains("hex_x_quat"), "{unknown}");
    let parameter = AnyModel::new("hex_x", &[("mass", 2.0)]).unwrap_err();
    assert!(
        parameter
            .to_string()
            .starts_with("model `hex_x` has no parameter `mass`"),
        "{parameter}"
    );
    let rule = AnyModel::new("quad_x", &[("m", -1.0)]).unwrap_err();
    assert_eq!(rule.to_string(), "parameter `m` must be positive, got -1");
    // a parameter set over the default reaches the model
    let heavy = AnyModel::new("hex_x", &[("m", 2.1)]).unwrap();
    let AnyModel::HexX(model) = heavy else {
        panic!("hex_x is the HexX variant");
    };
    assert_eq!(model.params().m, 2.1);
}

#[test]
fn the_single_precision_registry_rounds_the_f64_parameters_once() {
    use drone_dynamics::f32 as single;
    for name in drone_dynamics::MODELS {
        let narrow = single::AnyModel::new(name, &[("g", 9.81)]).unwrap();
        let wide = AnyModel::new(name, &[("g", 9.81)]).unwrap();
        let (info, wide_info) = (narrow.info(), wide.info());
        assert_eq!(info.state_labels, wide_info.state_labels);
        let x = vec![0.0_f32; info.state_len()];
        let u = vec![0.0_f32; info.input_len()];
        let mut out = vec![0.0_f32; info.state_len()];
        narrow.dynamics(&x, &u, &mut out).unwrap();
        assert!(out.iter().all(|v| v.is_finite()), "{name}: {out:?}");
    }
    // a set valid in f64 that does not fit an f32
    let error = single::AnyModel::new("quadrotor", &[("m", 1e39)]).unwrap_err();
    assert!(matches!(error, ModelError::Params(_)), "{error:?}");
}

/// `check_batch` refuses what the per-state `check` refuses, naming the
/// row; every rule of `check` reaches it (a NaN entry, a negative rotor
/// speed, gimbal lock past the cosine-free range, a quaternion off unit).
struct BatchCheck;

impl TypeVisitor for BatchCheck {
    type Output = ();
    fn visit<M: Model>(self) {
        let any = AnyModel::new(M::NAME, &[]).unwrap();
        let (nx, nu) = (M::STATE_LEN, M::INPUT_LEN);
        let rows = 5;
        let mut xs: Vec<f64> = (0..rows).flat_map(|_| M::REST.as_ref().to_vec()).collect();
        let mut us = vec![1.0; rows * nu];
        assert_eq!(any.check_batch(&xs, &us), Ok(rows), "{}", M::NAME);
        assert_eq!(any.check_batch(&[], &[]), Ok(0));
        // lengths that are not whole states name the argument
        let error = any.check_batch(&xs[1..], &us).unwrap_err();
        assert!(
            matches!(error, BatchError::Length(e) if e.argument == "x"),
            "{error:?}"
        );
        let error = any.check_batch(&xs, &us[1..]).unwrap_err();
        assert!(
            matches!(error, BatchError::Length(e) if e.argument == "u"),
            "{error:?}"
        );
        // a NaN in row 3: the batch names the row, the per-state check the entry
        xs[3 * nx + nx - 1] = f64::NAN;
        let per_state = any
            .check(&xs[3 * nx..4 * nx], &us[3 * nu..4 * nu])
            .unwrap_err();
        let error = any.check_batch(&xs, &us).unwrap_err();
        let CallError::Input(expected) = per_state else {
            panic!("{per_state:?}")
        };
        // (the values are NaN, so compared by their messages)
        assert!(
            matches!(error, BatchError::Input { row: 3, .. }),
            "{error:?}"
        );
        assert_eq!(error.to_string(), format!("row 3: {expected}"));
        assert!(error.to_string().starts_with("row 3: "), "{error}");
        xs[3 * nx + nx - 1] = 0.0;
        // the input rule (a rotor-speed model refuses a negative speed)
        us[nu] = -1.0;
        let refused = any.check(&xs[..nx], &us[nu..2 * nu]).is_err();
        assert_eq!(any.check_batch(&xs, &us).is_err(), refused, "{}", M::NAME);
        if refused {
            assert!(matches!(
                any.check_batch(&xs, &us),
                Err(BatchError::Input { row: 1, .. })
            ));
        }
        us[nu] = 1.0;
        // the attitude rules, in the last row
        let last = (rows - 1) * nx;
        match M::ATTITUDE {
            Attitude::Euler => {
                let theta = M::ATTITUDE_ENTRIES[1];
                for (pitch, singular) in [
                    (1.569_999, false),
                    (1.571, false),
                    (core::f64::consts::FRAC_PI_2, true),
                    (-core::f64::consts::FRAC_PI_2, true),
                    (3.0 * core::f64::consts::FRAC_PI_2, true),
                ] {
                    xs[last + theta] = pitch;
                    let error = any.check_batch(&xs, &us);
                    assert_eq!(
                        error.is_err(),
                        singular,
                        "{} theta = {pitch}: {error:?}",
                        M::NAME
                    );
                    assert_eq!(any.check(&xs[last..], &us[..nu]).is_err(), singular);
                }
            }
            Attitude::Quaternion => {
                xs[last + M::ATTITUDE_ENTRIES[0]] = 1.1;
                let error = any.check_batch(&xs, &us).unwrap_err();
                assert!(
                    matches!(error, BatchError::Input { row: 4, .. }),
                    "{error:?}"
                );
            }
        }
    }
}

#[test]
fn check_batch_names_the_first_refused_row() {
    for name in drone_dynamics::MODELS {
        visit_model_type(name, BatchCheck).unwrap();
    }
}

/// What code generic over the precision computes through `SliceModel`.
fn through_slices<S: SliceModel>(name: &str, x: &[S::Real], u: &[S::Real]) -> Vec<S::Real> {
    let model = S::new(name, &[("m", 1.5)]).unwrap();
    assert_eq!(model.param("m"), Some(1.5));
    assert_eq!(model.param("mass"), None);
    let info = model.info();
    let mut out = vec![S::Real::default(); info.state_len()];
    model.check(x, u).unwrap();
    model.dynamics(x, u, &mut out).unwrap();
    out
}

#[test]
fn slice_model_is_any_model_in_either_precision() {
    use drone_dynamics::f32 as single;
    let wide = AnyModel::new("hex_x", &[("m", 1.5)]).unwrap();
    let narrow = single::AnyModel::new("hex_x", &[("m", 1.5)]).unwrap();
    let info = wide.info();
    let x: Vec<f64> = (0..info.state_len()).map(|i| 0.01 * i as f64).collect();
    let u = vec![70.0; info.input_len()];
    let mut expected = vec![0.0; info.state_len()];
    wide.dynamics(&x, &u, &mut expected).unwrap();
    assert_eq!(through_slices::<AnyModel>("hex_x", &x, &u), expected);
    let (x32, u32): (Vec<f32>, Vec<f32>) = (
        x.iter().map(|&v| v as f32).collect(),
        u.iter().map(|&v| v as f32).collect(),
    );
    let mut expected32 = vec![0.0_f32; info.state_len()];
    narrow.dynamics(&x32, &u32, &mut expected32).unwrap();
    assert_eq!(
        through_slices::<single::AnyModel>("hex_x", &x32, &u32),
        expected32
    );
}
