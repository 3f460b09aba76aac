//! The registry's layouts against docs/model.md.

use super::fixtures::layout;
use crate::px4::layout::Px4Layout;

#[test]
fn the_layouts_are_docs_model_md_tables() {
    // docs/model.md "Shipped airframes": turning seen from above
    assert_eq!(
        layout("quadrotor").counter_clockwise,
        [false, true, false, true]
    );
    assert_eq!(
        layout("quad_x").counter_clockwise,
        [true, true, false, false]
    );
    assert_eq!(
        layout("hex_x").counter_clockwise,
        [false, true, false, true, true, false]
    );
    assert_eq!(
        layout("octa_cox").counter_clockwise,
        [true, false, true, false, true, false, true, false]
    );
    assert_eq!(layout("quadrotor").px4_motor, [1, 2, 3, 4]);
    for layout in [
        layout("quadrotor"),
        layout("quad_x"),
        layout("hex_x"),
        layout("octa_cox"),
    ] {
        let n = layout.rotor_count();
        assert_eq!(layout.px4_motor.len(), n);
        assert_eq!(layout.counter_clockwise.len(), n);
        assert_eq!(layout.axis.len(), n);
        for motor in 1..=n {
            assert!(layout.rotor_of_motor(motor).is_some(), "{}", layout.model);
        }
        let same = Px4Layout::for_model(layout.model).unwrap();
        assert_eq!(same.model, layout.model);
        let quat = Px4Layout::for_model(&format!("{}_quat", layout.model)).unwrap();
        assert_eq!(quat.model, layout.model);
    }
    assert!(Px4Layout::for_model("rigid_body").is_none());
}
