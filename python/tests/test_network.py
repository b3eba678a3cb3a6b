"""The network from Python (docs/imperfect-information.md): a controller's view holds what each
link delivered and its age, so a user's own law hears through the same network as the paper's;
Simulation.links has the counters links.csv has."""

import csv

import numpy as np

import ptnsb


def test_a_controller_hears_the_leader_fifty_steps_late():
    leader = []
    held = []

    def law(view):
        leader.append(view.leader_position.copy())
        link = int(np.flatnonzero(view.received_senders == 0)[0])  # L -> 1
        held.append((view.received[link].copy(), view.received_ages[link]))
        return view.nominal

    sim = ptnsb.Simulation(ptnsb.load_scene("paper-delay"), controller=law)
    sim.step(200)
    for k in range(50, 200):
        value, age = held[k]
        np.testing.assert_array_equal(value, leader[k - 50])
        assert age == 50 * 1e-3
    # Before the first delivery the link holds the leader's start, as old as the run.
    np.testing.assert_array_equal(held[10][0], leader[0])
    assert abs(held[10][1] - 10e-3) < 1e-12


def test_without_a_network_the_view_holds_the_current_values():
    seen = {}

    def law(view):
        seen["received"] = view.received.copy()
        seen["ages"] = view.received_ages.copy()
        seen["estimates"] = view.estimates.copy()
        seen["senders"] = view.received_senders.copy()
        seen["leader"] = view.leader_position.copy()
        return view.nominal

    sim = ptnsb.Simulation(ptnsb.load_scene("paper-corrected"), controller=law)
    sim.step(30)
    assert sim.links is None
    assert not seen["ages"].any()
    for row, sender in zip(seen["received"], seen["senders"]):
        expected = seen["leader"] if sender == 0 else seen["estimates"][sender - 1]
        np.testing.assert_array_equal(row, expected)


def test_the_links_counters_are_those_of_links_csv(tmp_path):
    scene = ptnsb.load_scene("paper-lossy")
    sim = ptnsb.Simulation(scene)
    while not sim.done:
        sim.step(1000)
    links = sim.links
    ptnsb.run(scene, out=str(tmp_path / "run"), video=False, figures=False)
    with open(tmp_path / "run" / "links.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == len(links["sent"]) == 4
    for k, row in enumerate(rows):
        for column in ("sent", "delivered", "dropped"):
            assert int(row[column]) == links[column][k], (k, column)
        assert abs(float(row["max_age"]) - links["max_age"][k]) < 1e-12
    assert links["dropped"].sum() > 0


def test_a_fixed_delay_delivers_all_but_the_last_messages_and_ages_them_by_it():
    sim = ptnsb.Simulation(ptnsb.load_scene("paper-delay"))
    while not sim.done:
        sim.step(1000)
    links = sim.links
    # 6001 steps exchanged, 50 steps of delay: the last 50 of each link's messages in flight.
    assert list(links["sent"]) == [6001] * 4
    assert list(links["delivered"]) == [6001 - 50] * 4
    assert list(links["dropped"]) == [0] * 4
    assert np.allclose(links["max_age"], 0.05)
    assert np.allclose(links["time_in_range"], 6.001)


def test_the_scene_says_what_its_network_is():
    network = ptnsb.load_scene("paper-lossy").network
    assert network["loss"]["model"] == "gilbert_elliott"
    assert abs(network["loss"]["mean"] - 0.02 / 0.22) < 1e-15
    assert network["rate"] is None and network["links"] == 4
    assert ptnsb.load_scene("paper-corrected").network is None
    delayed = ptnsb.load_scene("paper-corrected").with_overrides({"network.delay": 0.02})
    assert delayed.network["delay"] == {"min": 0.02, "max": 0.02}
