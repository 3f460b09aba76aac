//! The rotor table of a model as PX4 sees it: which PX4 motor each of our
//! rotors is, its turning direction and thrust axis, and how its position
//! is a parameter of the model.

use drone_dynamics::Multirotor;

/// How a model's rotor positions map to its parameters: the generated
/// crate's [`drone_dynamics::RotorPositions`].
pub use drone_dynamics::RotorPositions as Positions;

/// The rotor table of a model as PX4 sees it: for each of our rotors (in
/// our numbering, entry `k - 1` for rotor `k`) its label, PX4 motor number,
/// turning direction and thrust axis, and how the positions are parameters.
#[derive(Clone, Copy, Debug)]
pub struct Px4Layout<'a> {
    /// The model (airframe) name, as in messages and `codegen/airframes/MODEL.toml`.
    pub model: &'static str,
    /// Our rotor labels `n1, n2, ...`, one per rotor.
    pub labels: &'a [&'static str],
    /// The PX4 motor number of each of our rotors (1-based: motor `M` is
    /// `CA_ROTOR{M-1}_*`); each number from 1 to the rotor count once.
    pub px4_motor: &'a [u32],
    /// Whether each of our rotors turns counter-clockwise seen from where
    /// its thrust points (PX4's positive `CA_ROTOR{i}_KM`).
    pub counter_clockwise: &'a [bool],
    /// The unit thrust axis of each of our rotors, body axes FRD
    /// (`[0, 0, -1]` pushes up).
    pub axis: &'a [[f64; 3]],
    /// How the rotor positions are parameters of the model.
    pub positions: Positions,
}

impl Px4Layout<'static> {
    /// The rotor table of the rotor-speed model `M` (its airframe's: a
    /// quaternion model flies that of its Euler-angle twin).
    pub fn of<M: Multirotor<NX, NU>, const NX: usize, const NU: usize>() -> Self {
        Px4Layout {
            model: M::AIRFRAME,
            labels: const { &M::ROTOR_LABELS },
            px4_motor: const { &M::PX4_MOTOR },
            counter_clockwise: const { &M::COUNTER_CLOCKWISE },
            axis: const { &M::AXIS },
            positions: M::POSITIONS,
        }
    }

    /// The layout of the rotor-speed model called `model` (one of
    /// [`drone_dynamics::MODELS`]); `None` for any other name (`rigid_body`
    /// has no rotors).
    pub fn for_model(model: &str) -> Option<Self> {
        drone_dynamics::visit_model_type(model, LayoutOf).flatten()
    }
}

/// The layout of a rotor-speed model type.
struct LayoutOf;

impl drone_dynamics::TypeVisitor for LayoutOf {
    type Output = Option<Px4Layout<'static>>;
    fn visit<M: drone_dynamics::Model>(self) -> Self::Output {
        None
    }
    fn visit_multirotor<const NX: usize, const NU: usize, M: Multirotor<NX, NU>>(
        self,
    ) -> Self::Output {
        Some(Px4Layout::of::<M, NX, NU>())
    }
}

impl Px4Layout<'_> {
    /// The number of rotors.
    pub fn rotor_count(&self) -> usize {
        self.labels.len()
    }

    /// Our rotor index (0-based: rotor `k` is `k - 1`) of PX4 motor
    /// `motor` (1-based), if the model has that motor.
    pub fn rotor_of_motor(&self, motor: usize) -> Option<usize> {
        self.px4_motor
            .iter()
            .position(|&m| usize::try_from(m) == Ok(motor))
    }

    /// Our rotor index (0-based) of PX4 motor index `index` (0-based, the
    /// `i` of `CA_ROTOR{i}`), for `index` below the rotor count.
    ///
    /// # Panics
    ///
    /// If the layout has no such motor: its `px4_motor` does not number the
    /// rotors 1 to the rotor count.
    pub fn rotor_of_index(&self, index: usize) -> usize {
        self.rotor_of_motor(index + 1)
            .unwrap_or_else(|| panic!("`{}` has no PX4 motor {}", self.model, index + 1))
    }
}
