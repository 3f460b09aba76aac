"""The airframe files and their loader (`codegen/airframe.py`, schema in `codegen/airframes/README.md`).

Every shipped file loads; each broken variant of a valid file is refused
with a message that names the file, the rotor and the field.
"""

import os
import re
import tomllib

import pytest

import airframe
from airframe import AirframeError

VALID = '''
name = "{name}"
doc = "A test airframe."
rotor_count = 2

[mass]
m = 1.0
Jx = 0.01
Jy = 0.01
Jz = 0.02
Jxz = 0.0

[propeller]
D = 0.2
Jp = 5.0e-5
CT0 = 0.1
CT1 = 0.0
CT2 = 0.0
CQ0 = 0.007
CQ1 = 0.0
CQ2 = 0.0

[drag]
Kc = 0.2

[geometry]
position_unit = "m"

[[rotor]]
number = 1
name = "right"
position = [0.0, 0.3, 0.0]
axis = [0.0, 0.0, -1.0]
direction = "cw"
px4_motor = 1

[[rotor]]
number = 2
name = "left"
position = [0.0, -0.3, 0.0]
axis = [0.0, 0.0, -1.0]
direction = "ccw"
px4_motor = 2
'''


def write(tmp_path, text, name="test_frame"):
    path = tmp_path / f"{name}.toml"
    path.write_text(text.replace("{name}", name))
    return path


def refused(tmp_path, old, new, count=1):
    """The message of the loader on the valid file with `old` replaced by `new` (`count` times)."""
    text = VALID.replace("{name}", "test_frame")
    assert text.count(old) >= count, old
    path = write(tmp_path, text.replace(old, new, count))
    with pytest.raises(AirframeError) as failure:
        airframe.load_file(path)
    message = str(failure.value)
    assert message.startswith(f"{path}: "), message  # the file comes first
    return message


def test_the_valid_example_loads(tmp_path):
    af = airframe.load_file(write(tmp_path, VALID))
    assert af.rotor_count == 2 and af.scale is None and af.position_unit == "m"
    assert [r.turning for r in af.rotors] == [-1, +1]
    assert af.rotors[0].position == (0.0, 0.3, 0.0) and af.defaults["CQ0"] == 0.007


@pytest.mark.parametrize("name", airframe.shipped())
def test_every_shipped_file_loads_and_is_numbered_like_px4(name):
    af = airframe.load(name)
    assert af.name == name and af.rotor_count == len(af.rotors)
    assert sorted(r.px4_motor for r in af.rotors) == list(range(1, af.rotor_count + 1))
    assert {r.direction for r in af.rotors} == {"cw", "ccw"}
    # as many rotors turn each way, so that the yaw torques can cancel
    assert sum(r.turning for r in af.rotors) == 0


def test_the_shipped_airframes():
    # the folder's files, sorted: the list of airframes
    files = sorted(f[: -len(".toml")] for f in os.listdir(airframe.AIRFRAMES_DIR) if f.endswith(".toml"))
    assert airframe.shipped() == tuple(files) and "quadrotor" in files
    quadrotor = airframe.load("quadrotor")
    assert quadrotor.scale == airframe.PositionScale("l", 2, 0.32) and quadrotor.position_unit == "l/2"


def test_an_unknown_file_is_named(tmp_path):
    with pytest.raises(AirframeError, match=r"nowhere\.toml: no such airframe file"):
        airframe.load_file(tmp_path / "nowhere.toml")


def test_not_toml(tmp_path):
    path = write(tmp_path, VALID + "\n[[rotor]\n")
    with pytest.raises(AirframeError, match=re.escape(f"{path}: not valid TOML")):
        airframe.load_file(path)


@pytest.mark.parametrize("field, section", [
    ("m", "mass"), ("Jxz", "mass"), ("D", "propeller"), ("CQ2", "propeller"), ("Kc", "drag"),
])
def test_a_missing_parameter_default(tmp_path, field, section):
    line = {"m": "m = 1.0\n", "Jxz": "Jxz = 0.0\n", "D": "D = 0.2\n", "CQ2": "CQ2 = 0.0\n", "Kc": "Kc = 0.2\n"}[field]
    message = refused(tmp_path, line, "")
    assert f"[{section}]: missing field '{field}'" in message


def test_a_missing_section(tmp_path):
    assert "missing field 'drag'" in refused(tmp_path, "[drag]\nKc = 0.2\n", "")


def test_an_unknown_field(tmp_path):
    message = refused(tmp_path, "Kc = 0.2\n", "Kc = 0.2\nKd = 0.1\n")
    assert "unknown field 'Kd' in section [drag]" in message
    message = refused(tmp_path, 'direction = "cw"\n', 'direction = "cw"\nspin = 1\n')
    assert "rotor 1: unknown field 'spin' in the rotor" in message


def test_a_missing_rotor_field(tmp_path):
    message = refused(tmp_path, 'direction = "ccw"\n', "")
    assert ": rotor 2: missing field 'direction'" in message
    message = refused(tmp_path, "px4_motor = 1\n", "")
    assert ": rotor 1: missing field 'px4_motor'" in message


def test_a_position_of_the_wrong_length(tmp_path):
    message = refused(tmp_path, "position = [0.0, -0.3, 0.0]", "position = [0.0, -0.3]")
    assert ": rotor 2: field 'position': 2 components, not 3 (x, y, z)" in message
    message = refused(tmp_path, "axis = [0.0, 0.0, -1.0]", "axis = [0.0, 0.0, -1.0, 0.0]")
    assert ": rotor 1: field 'axis': 4 components, not 3" in message


def test_a_zero_axis(tmp_path):
    message = refused(tmp_path, "axis = [0.0, 0.0, -1.0]\ndirection = \"ccw\"", "axis = [0.0, 0.0, 0.0]\ndirection = \"ccw\"")
    assert ": rotor 2: field 'axis': the zero vector has no direction" in message


def test_a_non_unit_axis(tmp_path):
    message = refused(tmp_path, "axis = [0.0, 0.0, -1.0]", "axis = [0.0, 0.1, -1.0]")
    assert ": rotor 1: field 'axis': [0.0, 0.1, -1.0] has length" in message and "not 1" in message


def test_an_unknown_turning_direction(tmp_path):
    message = refused(tmp_path, 'direction = "cw"', 'direction = "CW"')
    assert ": rotor 1: field 'direction': unknown turning direction 'CW'" in message
    assert '"cw"' in message and '"ccw"' in message


def test_a_duplicate_motor_number(tmp_path):
    message = refused(tmp_path, "px4_motor = 2", "px4_motor = 1")
    assert ": rotor 2: field 'px4_motor': motor 1 is already rotor 1's" in message


def test_a_motor_number_beyond_the_rotor_count(tmp_path):
    message = refused(tmp_path, "px4_motor = 2", "px4_motor = 3")
    assert ": rotor 2: field 'px4_motor': 3 is beyond the 2 rotors" in message


def test_a_rotor_count_mismatch(tmp_path):
    message = refused(tmp_path, "rotor_count = 2", "rotor_count = 3")
    assert "rotor_count = 3 but the file lists 2 rotors" in message


def test_rotors_out_of_order(tmp_path):
    message = refused(tmp_path, "number = 2", "number = 3")
    assert ": rotor 2: field 'number': 3, but rotors are listed in order" in message


@pytest.mark.parametrize("old, new, where", [
    ("m = 1.0", "m = nan", "field 'm': nan is not finite"),
    ("Jx = 0.01", "Jx = inf", "field 'Jx': inf is not finite"),
    ("position = [0.0, 0.3, 0.0]", "position = [0.0, inf, 0.0]", "rotor 1: field 'position[1]': inf is not finite"),
    ("axis = [0.0, 0.0, -1.0]", "axis = [nan, 0.0, -1.0]", "rotor 1: field 'axis[0]': nan is not finite"),
])
def test_non_finite_numbers(tmp_path, old, new, where):
    assert where in refused(tmp_path, old, new)


def test_wrong_types(tmp_path):
    assert "field 'm': '1.0' is not a number" in refused(tmp_path, "m = 1.0", 'm = "1.0"')
    assert "field 'rotor_count': 2.0 is not an integer" in refused(tmp_path, "rotor_count = 2", "rotor_count = 2.0")
    assert "rotor 1: field 'position': 'front' is not an array" in refused(
        tmp_path, "position = [0.0, 0.3, 0.0]", 'position = "front"')
    assert "rotor 1: field 'position[2]': True is not a number" in refused(
        tmp_path, "position = [0.0, 0.3, 0.0]", "position = [0.0, 0.3, true]")


def test_defaults_that_break_a_physical_constraint(tmp_path):
    assert "field 'm': -1.0 must be > 0" in refused(tmp_path, "m = 1.0", "m = -1.0")
    assert "field 'Kc': -0.2 must be >= 0" in refused(tmp_path, "Kc = 0.2", "Kc = -0.2")
    assert "not positive definite" in refused(tmp_path, "Jxz = 0.0", "Jxz = 0.5")


def test_the_name_must_be_the_file_name(tmp_path):
    assert "field 'name': 'other' differs from the file name 'test_frame'" in refused(
        tmp_path, 'name = "test_frame"', 'name = "other"')


def test_a_scaled_position_unit(tmp_path):
    text = VALID.replace("{name}", "test_frame").replace('position_unit = "m"', 'position_unit = "l/2"\nl = 0.6')
    af = airframe.load_file(write(tmp_path, text))
    assert af.scale == airframe.PositionScale("l", 2, 0.6) and af.defaults["l"] == 0.6
    message = refused(tmp_path, 'position_unit = "m"', 'position_unit = "l/2"')
    assert "[geometry]: missing field 'l'" in message
    message = refused(tmp_path, 'position_unit = "m"', 'position_unit = "2*l"')
    assert "[geometry]: field 'position_unit': '2*l' is neither" in message
    message = refused(tmp_path, 'position_unit = "m"', 'position_unit = "l"\nl = -1.0')
    assert "[geometry]: field 'l': -1.0 must be > 0" in message


def test_a_message_names_a_shipped_file_relative_to_the_repository():
    broken = os.path.join(airframe.AIRFRAMES_DIR, "quadrotor.toml")
    with open(broken, "rb") as f:
        data = tomllib.load(f)
    data["rotor"][2]["direction"] = "sideways"
    with pytest.raises(AirframeError, match=r"^codegen/airframes/quadrotor\.toml: rotor 3: field 'direction'"):
        airframe.parse(data, broken)
