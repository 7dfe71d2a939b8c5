"""The ``sensors:`` value: presets, overrides and one-line refusals."""

import math

import pytest

from autopilot.core.errors import AutopilotError
from autopilot.sensors.config import (
    FIGURES,
    IDEAL,
    REALISTIC,
    SensorConfig,
    describe_figures,
    sensor_config,
    sensor_setting,
)


def test_presets_and_overrides():
    assert sensor_config("ideal") is IDEAL and IDEAL.ideal and IDEAL.name == "ideal"
    assert sensor_config(None) is REALISTIC   # a mission without sensors: realistic
    assert sensor_config("realistic") is REALISTIC and REALISTIC.name == "realistic"
    # the realistic preset's figures (docs/sensors.md)
    assert (REALISTIC.imu_rate_hz, REALISTIC.gyro_noise_rps, REALISTIC.accel_noise_mps2) == (
        100.0, 0.01, 0.1)
    assert (REALISTIC.gps_rate_hz, REALISTIC.gps_latency_s, REALISTIC.gps_pos_noise_m,
            REALISTIC.gps_vel_noise_mps) == (5.0, 0.1, 0.8, 0.1)
    assert (REALISTIC.baro_rate_hz, REALISTIC.baro_noise_m, REALISTIC.baro_drift_10min_m) == (
        20.0, 0.1, 0.5)
    assert (REALISTIC.pitot_noise_mps, REALISTIC.mag_noise_deg) == (0.2, 0.5)
    cfg = sensor_config({"gps_latency_s": 0.2, "mag_noise_deg": 1})
    assert cfg.gps_latency_s == 0.2 and cfg.mag_noise_deg == 1.0 and not cfg.ideal
    assert cfg.pitot_noise_mps == REALISTIC.pitot_noise_mps
    assert cfg.name == "custom" and cfg.overrides() == {"gps_latency_s": 0.2,
                                                         "mag_noise_deg": 1.0}
    assert sensor_config(cfg) is cfg
    assert sensor_config({}) == REALISTIC
    assert set(FIGURES) == {f for f in SensorConfig.__dataclass_fields__ if f != "ideal"}
    assert len(describe_figures()) == len(FIGURES)
    assert SensorConfig.walk_density(0.5) == pytest.approx(0.5 / math.sqrt(600.0))


@pytest.mark.parametrize("value, expect", [
    ("realistc", "sensors: 'realistc' is not a preset; allowed: ideal, realistic or a "
                 "mapping"),
    (3, "sensors: is the number 3; allowed: ideal, realistic or a mapping"),
    ([1, 2], "sensors: is a list; allowed: ideal, realistic"),
    ({"gps_noise": 1}, "sensors.gps_noise: unknown key; allowed: imu_rate_hz, "
                       "gyro_noise_rps"),
    ({"gps_rate_hz": 0}, "sensors.gps_rate_hz: 0 is out of range; allowed: from 0.2 to "
                         "20 Hz"),
    ({"gyro_noise_rps": -0.1}, "sensors.gyro_noise_rps: -0.1 is out of range; allowed: "
                               "from 0 to 1 rad/s"),
    ({"pitot_noise_mps": "0.2"}, "sensors.pitot_noise_mps: is the string '0.2'; allowed: "
                                 "a number from 0 to 10 m/s"),
    ({"mag_noise_deg": True}, "sensors.mag_noise_deg: is the boolean true; allowed: a "
                              "number"),
    ({"baro_noise_m": float("nan")}, "sensors.baro_noise_m: nan is not finite"),
    ({"imu_rate_hz": 1000}, "sensors.imu_rate_hz: 1000 is out of range; allowed: from 10 "
                            "to 120 Hz"),
    ({"gps_latency_s": None}, "sensors.gps_latency_s: is empty; allowed: a number"),
])
def test_a_bad_sensors_value_is_one_line_naming_the_key(value, expect):
    with pytest.raises(AutopilotError) as exc:
        sensor_config(value, "missions/x.yaml")
    msg = str(exc.value)
    assert msg.startswith("missions/x.yaml: ") and "\n" not in msg
    assert expect in msg, msg


def test_a_mapping_may_seed_the_noise():
    assert sensor_setting("realistic") == (REALISTIC, None)
    assert sensor_setting(None) == (REALISTIC, None)
    assert sensor_setting("ideal") == (IDEAL, None)
    assert sensor_setting({"seed": 7}) == (REALISTIC, 7)
    cfg, seed = sensor_setting({"seed": 0, "gps_rate_hz": 10})
    assert seed == 0 and cfg.gps_rate_hz == 10.0 and cfg.name == "custom"


@pytest.mark.parametrize("value, expect", [
    ({"seed": -1}, "sensors.seed: -1 is out of range; allowed: from 0 to 2147483647"),
    ({"seed": 1.5}, "sensors.seed: is the number 1.5; allowed: an integer"),
    ({"sed": 3}, "sensors.sed: unknown key; allowed: imu_rate_hz"),
    ({"seed": 3, "gps_rate_hz": 50}, "sensors.gps_rate_hz: 50 is out of range"),
])
def test_a_bad_seed_is_one_line_naming_the_key(value, expect):
    with pytest.raises(AutopilotError) as exc:
        sensor_setting(value, "missions/x.yaml")
    msg = str(exc.value)
    assert msg.startswith("missions/x.yaml: ") and "\n" not in msg
    assert expect in msg, msg
