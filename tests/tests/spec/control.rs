//! Spec pins of what `dronegen-control` computes from the model (hover trim
//! and allocation at the default airframe).
