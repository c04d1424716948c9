"""The Foxglove scene of a run (`/scene`, `/tf`) and every other channel: each message of every
channel validates against its channel's JSON schema, the scene uses Foxglove's schema names, and
the frames it moves put the bodies where sb-model's kinematics does."""

import json

import jsonschema
import numpy as np
import pytest
from mcap.reader import make_reader

import switchblade as sb


def quat_rotate(q, v):
    """Rotates v by the unit quaternion q = (x, y, z, w)."""
    x, y, z, w = q
    u = np.array([x, y, z])
    return v + 2.0 * np.cross(u, np.cross(u, v) + w * v)


@pytest.fixture(scope="module")
def climb_log(tmp_path_factory):
    path = tmp_path_factory.mktemp("scene") / "climb.mcap"
    run = sb.simulate("climb", params=sb.Params(sigma_S=8.0), out=path)
    assert run["completed"], run["end"]
    return path, run


def test_every_message_of_every_channel_validates_against_its_schema(climb_log):
    path, run = climb_log
    counts = {}
    with open(path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        validators = {}
        for channel in summary.channels.values():
            schema = summary.schemas[channel.schema_id]
            assert schema.encoding == "jsonschema" and channel.message_encoding == "json"
            doc = json.loads(schema.data)
            jsonschema.Draft202012Validator.check_schema(doc)
            validators[channel.topic] = (schema.name, jsonschema.Draft202012Validator(doc))
        for _, channel, message in reader.iter_messages():
            name, validator = validators[channel.topic]
            validator.validate(json.loads(message.data))
            counts[channel.topic] = counts.get(channel.topic, 0) + 1
    assert validators["/scene"][0] == "foxglove.SceneUpdate"
    assert validators["/tf"][0] == "foxglove.FrameTransforms"
    assert counts["/scene"] == 1 and counts["/tf"] == counts["/state"] == len(run["t"]) > 1000
    assert set(counts) >= {"/state", "/sensors", "/estimate", "/command", "/mode", "/events", "/scene", "/tf"}
    # The validator is not vacuous: a broken message fails.
    with pytest.raises(jsonschema.ValidationError):
        validators["/tf"][1].validate({"transforms": [{"timestamp": {"sec": -1, "nsec": 0}}]})


def test_the_frames_put_the_bodies_where_the_kinematics_does(climb_log):
    path, run = climb_log
    log = sb.read_log(path)
    p = sb.Params(sigma_S=8.0)
    scene = log["/scene"]["entities"][0]
    entities = {e["id"]: e for e in scene}
    assert {"step", "tread_assembly", "chassis", "com"} <= set(entities)
    tread_com_local = np.array([entities["tread_assembly"]["spheres"][0]["pose"]["position"][k] for k in "xyz"])
    chassis_com_local = np.array([entities["chassis"]["spheres"][0]["pose"]["position"][k] for k in "xyz"])
    transforms = log["/tf"]["transforms"]
    q = log["/state"]["q"]
    checked = 0
    for i in range(0, len(q), 97):
        frames = {tf["child_frame_id"]: tf for tf in transforms[i]}
        pose = sb.pose(p, q[i])

        def place(frame, local):
            tf = frames[frame]
            t = np.array([tf["translation"][k] for k in "xyz"])
            r = [tf["rotation"][k] for k in "xyzw"]
            world = t + quat_rotate(r, local)
            assert abs(world[1]) < 1e-12  # the robot stays in the plane y = 0
            return np.array([world[0], world[2]])  # Foxglove's xz is the model's XY

        np.testing.assert_allclose(place("tread_assembly", tread_com_local), pose["tread_com"], atol=1e-12)
        np.testing.assert_allclose(place("chassis", chassis_com_local), pose["chassis_com"], atol=1e-12)
        np.testing.assert_allclose(place("com", np.zeros(3)), pose["com"], atol=1e-12)
        # The tread end (the belt box's far face, on the tread surface) where pose puts it.
        belt = entities["tread_assembly"]["cubes"][0]
        length = belt["size"]["x"]
        np.testing.assert_allclose(place("tread_assembly", np.array([length, 0.0, -p.r])), pose["tread_end"], atol=1e-12)
        checked += 1
    assert checked >= 10
    # The step's edge is the cylinder of radius rho at the origin.
    edge = entities["step"]["cylinders"][0]
    assert edge["size"]["x"] == pytest.approx(2 * p.rho)
