//! The generated registry: `MODELS` is the IR folder's models with a model
//! type, each model's rotor table is its airframe file's, and `AnyModel`
//! (by name, over slices) computes what the typed model computes, with
//! errors that name the model, the parameter or the argument.

use drone_dynamics::{
    AnyModel, Model, ModelError, Multirotor, ParameterSet, Rotorcraft, TypeVisitor,
    visit_model_type,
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
