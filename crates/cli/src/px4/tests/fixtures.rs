//! What the PX4 tests share: the layouts, PX4's x500 airframe script, and
//! applying a text.

use crate::px4::error::Px4Error;
use crate::px4::layout::Px4Layout;
use crate::px4::params::parse;
use crate::px4::rules::apply;
use drone_dynamics::ParameterSet;

/// The layout of the model `name`, which the registry knows.
pub fn layout(name: &str) -> Px4Layout<'static> {
    Px4Layout::for_model(name).expect("a rotor-speed model")
}

/// The CA_ROTOR lines (and a few of the others around them) of PX4's
/// SITL airframe ROMFS/px4fmu_common/init.d-posix/airframes/4001_gz_x500,
/// transcribed.
pub const X500: &str = "\
#!/bin/sh
#
# @name Gazebo x500
#
# @type Quadrotor
#

. ${R}etc/init.d/rc.mc_defaults

PX4_SIMULATOR=${PX4_SIMULATOR:=gz}

param set-default SIM_GZ_EN 1

param set-default CA_AIRFRAME 0
param set-default CA_ROTOR_COUNT 4

param set-default CA_ROTOR0_PX 0.13
param set-default CA_ROTOR0_PY 0.22
param set-default CA_ROTOR0_KM  0.05

param set-default CA_ROTOR1_PX -0.13
param set-default CA_ROTOR1_PY -0.20
param set-default CA_ROTOR1_KM  0.05

param set-default CA_ROTOR2_PX 0.13
param set-default CA_ROTOR2_PY -0.22
param set-default CA_ROTOR2_KM -0.05

param set-default CA_ROTOR3_PX -0.13
param set-default CA_ROTOR3_PY 0.20
param set-default CA_ROTOR3_KM -0.05

param set-default MPC_THR_HOVER 0.60
";

/// Applies `text`, read from `file.params`, to `params`.
pub fn apply_text<P: ParameterSet>(
    params: &mut P,
    layout: &Px4Layout,
    text: &str,
) -> Result<Vec<String>, Px4Error> {
    apply(params, layout, &parse(text, "file.params").expect("parses"))
}
