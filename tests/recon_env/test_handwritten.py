"""The hand-written sets: the suite and the validation set, frozen, solvable, mostly outside
the generator; the suite never trained, validated or picked on, the validation set never trained
on."""

from __future__ import annotations

import tomllib
from pathlib import Path

import pytest

from recon_env.generator import list_presets, load_distribution, outside
from recon_env.handwritten import SUITE, VALIDATION, content_hash
from recon_env.oracle import fly
from recon_env.scenario import ScenarioError, load_scenario
from recon_env.seeds import VALIDATION_SET

ROOT = Path(__file__).resolve().parents[2]
# Frozen before any tree was flown on them. Never edit a version's hashes: a changed set is a
# new version folder (recon_env/SET/vN) with its own entry here, the old one kept beside it.
FROZEN = {
    "suite": {
        "v1": {
            "airborne_start_far.toml":
                "a0f4d011d6708fa44c52d173f19f6914078057908cd5b049ddde6b27c6bb0aed",
            "area_off_route.toml":
                "d7589e4aefa58a41e2afe97c60b6360bfd651a8165092fe6d293e36c06c7eace",
            "big_area_short_sensor.toml":
                "8e1495fd03aafae372fc217eaf228d015899f5bfbfb2407ed1d27db518bf8f73",
            "deep_strike.toml":
                "bc7ce49c451e56b5a2ddc533e8c2d7508a2f5d4a834f4b79a6ec7cee7b91f179",
            "fast_fighter_over_area.toml":
                "5c74990a1950dc5b19922e473db566da12dc0d7128baec4acb078743d0b29ccb",
            "fighters_near_home.toml":
                "c94d24d743c17b162fea7cc150b4c6561cf45c7a171b693cf324e67a0a7dd9a0",
            "guarded_target_deep.toml":
                "e638e3c27dbe8e346f6aa30523577a3475808149588fea9fd115b2a2348b6e39",
            "long_dwell.toml":
                "397ada469655654940391a89af1c1fff5ec2322016400c8346af79f64acda210",
            "narrow_field_of_view.toml":
                "f2ba1b9b96ae6d1f9b70eacbafef615ccc6248560850a876c9d94cbdc7aa1b09",
            "narrow_sensor_only.toml":
                "c2db9c12871866f4c2f6c225c7c0ec7f784e39ebc6ab28afe4f23474226fe0cd",
            "sam_belt_wide.toml":
                "25d64f647b771703b14a9583fa9ae2b97af0784123aec0bc4d3f8f53487d1034",
            "sam_on_area_edge.toml":
                "13b5f862adf382da0a67c20984b45731ffaba0cb68cf7718d39aba2ad2bc3859",
            "short_comms.toml":
                "f3a966479cd5ea697d9842bebbd12841a72b2b89630061729d0776c45cfc412c",
            "tight_fuel_detour_route.toml":
                "31f88efdd2c1df2bf1771fa6d1f5345bb5938afd39ee1cbb524b29f78d7b6876",
            "tight_time.toml":
                "8ca896b57aeef00b67ccfc20fd2d1de87e5e68c5015457f82c04510ca8c1c80c",
        },
    },
    "validation": {
        "v1": {
            "deep_airborne_start.toml":
                "1a692aec0c469dabadf2360ad0764695a62c28f6f3066c8c2a39706635f62122",
            "detect_far_classify_close.toml":
                "3b14bac733023fcf362c895c85eb532511bfa2d931e7ae75d76b1e93652cb8fb",
            "far_area_high_transit.toml":
                "1dd6023194d3fbb484d582fe46afd1735228a7be88fecd8147cf9202d2ab15d1",
            "fast_interceptor_loop.toml":
                "46f92ae3294e94363066ebf7534bfde636e094dd5b7c506eed36e9f35f292ccb",
            "fighter_swarm.toml":
                "32eee4d7ce1115805b521f6e0bb3944ff1e6462190ae012049c6b5b2eaf4c4ec",
            "giant_area_long_sensor.toml":
                "93cb52899ac03f6e7127c47e4bccd219c4f395bbf2b8a59e889518ebf8598b8e",
            "guarded_target_twin_sites.toml":
                "38b8a78caff1077eee2e4e5c7dd95a21732df2bf34479e516391d2ed4ddb7155",
            "layered_defences.toml":
                "824dad9b88d0a30424bf13133119fcb45d256ef9f79be8d68253b928ce9d1daf",
            "long_uplink_far_area.toml":
                "b2b750ad06d4a1e2f5fda54281fd1951b81d87cfeba6902e2ea27d2bdae9f180",
            "low_level_under_high_patrol.toml":
                "e51602a62b77bee512a6c96c9a7a4bf3dbea03cae7b37c19925cb4a47c4d0146",
            "narrow_fov_no_wide_dwell.toml":
                "b8e42a48f0d45a3667f65f5c7861af92f39ce5f20124979d43a03c196608aeb0",
            "report_near_home_only.toml":
                "90a78e48b265c688d728e521cbc3ffc4f398b61a40dc838427f067e88fe615c2",
            "roaming_sams.toml":
                "99d667fe7bbd857479261f0fcfc189ae1c13744b8dd57a0e12d43f760f39ed15",
            "route_circuit_past_area.toml":
                "d02fd849ba66998a44b099acb4239eca186df63a3e382ac47feb82584df7aac2",
            "sam_corridor.toml":
                "c5e5673e00ce3a998202530235f91f1f050b6977e43f18fe8c38d1ea80567a1b",
            "sam_ring_far_gap.toml":
                "ea18d46372b7953a43aa6037e11294e062210f1b33a0e6a4a1509a1883239f97",
            "sites_inside_area.toml":
                "61646bf91071a8db578d35ee072f9d24eb5ce87534836a279a2f4fd859c4a179",
            "tight_clock.toml":
                "a8e21c0cb9b47532481941f78016a61074d62e666c07862c555cc505c5c931f4",
            "tiny_area_short_sensor.toml":
                "eb8c4e99f6c7e3ee22a2122f3428d6f9e528b5d135aa8354e04ea626280001d5",
        },
        "v2": {
            "airborne_start_beyond_area.toml":
                "9f6adb49b26f7528da2b361fa12b39e1bed81998dc38fdc76665fae7f254b0da",
            "area_ringed_by_sams.toml":
                "df3c718107ab6893491e2665fc1cc3f5c4a69f4565e5c611af765b0c09c263e7",
            "cap_over_home_base.toml":
                "90cf748c4822d371963c6dcfe0f59eab962fc6e90242be19988d18e20df6f3b2",
            "close_in_classify.toml":
                "df553bc484e44336f55d218c6c89e29bcdb9cdfe0ab1f2da0382241a595045e0",
            "corridor_shadow_fighter.toml":
                "02e030bf9ac3e4dc3349870b996cef2992540f51790b15f77f88b16e67bde53b",
            "detour_route_short_fuel.toml":
                "0024884f032fa0f14710e5a5b79a3f17d75b8fa1195d3240f8741ec5e92d8fb6",
            "far_area_high_cruise.toml":
                "0b51eb184319a32dc190440c4793a1c5f63100157f67b909d269555de55ccdb7",
            "fighter_swarm_over_area.toml":
                "17798a5234338cc4ac22afa4fde05d7b0f530a5e1eb316e1e0c40dbc28885a36",
            "home_only_comms.toml":
                "918da05fb21deb8d9186d7ea2cde442c5de84e1da8c953039f6158b4281677a5",
            "huge_area_long_sensor.toml":
                "52d258d426bbee50f089f217f53c2b713101012090cafaf2cb19d28185d355b7",
            "long_stare_narrow_only.toml":
                "2527a7ea012e2ff172c1351b90129168423f2ee1b268705a6b20cf914bed9b09",
            "long_transmit_forward_report.toml":
                "2d4ba971eb5946a554d462b7cb6046714c01ae82bc0b797a81164a13a1a56107",
            "pinpoint_area_tunnel_vision.toml":
                "6d065fd2934005f98c3ef3b208e7d57e527e19b1589abfe722c4750a72bb4d40",
            "recover_at_other_base.toml":
                "9ae50ca7038e4c161ffea80160485cefa80b67d375f7a31f7dc420a1246a4b96",
            "sam_field_nine_sites.toml":
                "02f1f5b5c60343e745f8bbf8b31b355b81d8f98537e60f1282469d3c56ad50ad",
            "slalom_route_through_sams.toml":
                "49ed9287d8c562dcce19f5460c88e8331953209dba070a7928d1557f94a718c0",
            "sprint_time_limit.toml":
                "94debc2f02a906bdc0ea4856d11c8af7b7042b4fb4db2bfb4564fdc8fd423a8e",
            "standoff_sensor_exposure_scoring.toml":
                "e28d7a3e029f6ad31dacbdc3d38e4d013ec8fbe32a90e81f5cd436a7b3c1803c",
            "start_inside_sam_ring.toml":
                "cf5fb2b3e80c2d37b783bad4ca63b4c5ee1297a7adad2c0b346dc05b505c6d67",
            "target_between_two_sams.toml":
                "be150d3a97e533149ecb3f5d23622d0fb092f7447f4aac7928541d9ae3c0d270",
        },
    },
}
SETS = {"suite": SUITE, "validation": VALIDATION}
ORACLE_SEEDS = {"suite": range(10), "validation": range(VALIDATION_SET.start,
                                                        VALIDATION_SET.start + 10)}
VERSIONS = [(name, version) for name, hand in SETS.items() for version in hand.versions()]
FILES = [(name, path) for name, version in VERSIONS for path in SETS[name].files(version)]


@pytest.mark.parametrize("name", SETS)
def test_every_version_is_frozen_by_content(name):
    hand = SETS[name]
    assert set(hand.versions()) == set(FROZEN[name])
    for version, hashes in FROZEN[name].items():
        assert {p.name: content_hash(p) for p in hand.files(version)} == hashes, (
            f"{name} {version} changed: make a new version instead (docs/{name}.md)")


@pytest.mark.parametrize(("name", "version"), VERSIONS)
def test_every_version_has_a_dozen_tagged_missions(name, version):
    hand = SETS[name]
    scenarios = hand.load(version)
    assert len(scenarios) >= 12
    for path, sc in zip(hand.files(version), scenarios, strict=True):
        assert sc.kind == f"{name}:{path.stem}" and sc.name == sc.kind and sc.description


@pytest.mark.parametrize(("name", "version"), VERSIONS)
def test_at_least_half_lie_outside_every_training_preset(name, version):
    presets = [load_distribution(p) for p in list_presets()]
    scenarios = SETS[name].load(version)
    out = [sc.name for sc in scenarios if all(outside(d, sc) for d in presets)]
    assert len(out) >= len(scenarios) / 2, f"only {out} lie outside every preset"


def test_no_file_is_in_two_versions_or_sets_and_every_name_is_unique():
    hashes = [content_hash(path) for _, path in FILES]
    assert len(hashes) == len(set(hashes))
    names = [f"{name}:{path.stem}" for name, path in FILES]  # each file's scenario name
    assert len(names) == len(set(names)), "a stem repeats across versions"


@pytest.mark.parametrize(("name", "path"), FILES, ids=lambda x: getattr(x, "stem", x))
def test_the_oracle_solves_each_file_in_at_least_half_its_seeds(name, path):
    wins = sum(fly(path, seed).outcome == "success" for seed in ORACLE_SEEDS[name])
    assert wins >= 5, f"{path.name}: the oracle succeeded on {wins} of 10 seeds"


def test_validation_files_load_by_name_with_or_without_the_version():
    path = VALIDATION.files()[0]
    by_file = load_scenario(path)
    assert VALIDATION.names()[0] == f"validation:{VALIDATION.current}/{path.stem}"
    assert load_scenario(VALIDATION.names()[0]) == by_file
    assert load_scenario(f"validation:{path.stem}") == by_file


@pytest.mark.parametrize(("name", "needle"), [
    ("validation:no_such_mission", "validation:no_such_mission: no such validation file (files: "),
    ("validation:v9/x", "validation 'v9': no such version (versions: v1"),
])
def test_an_unknown_validation_name_is_a_one_line_error(name, needle):
    with pytest.raises(ScenarioError, match="^" + needle.replace("(", r"\(")):
        load_scenario(name)


def _strings(value):
    if isinstance(value, str):
        yield value
    elif isinstance(value, dict):
        for v in value.values():
            yield from _strings(v)
    elif isinstance(value, list):
        for v in value:
            yield from _strings(v)


def _config_files():
    return sorted(p for folder in ("ge/configs", "baselines/configs", "examples")
                  for p in (ROOT / folder).rglob("*.toml"))


def test_no_training_validation_or_report_config_references_the_suite():
    suite = {h for hashes in FROZEN["suite"].values() for h in hashes.values()}
    assert _config_files()
    for config in _config_files():
        for text in _strings(tomllib.loads(config.read_text())):
            assert not text.startswith("suite:"), f"{config}: names suite mission {text}"
            for candidate in (config.parent / text, ROOT / text):
                if candidate.suffix == ".toml" and candidate.is_file():
                    assert content_hash(candidate) not in suite, (
                        f"{config}: {text} is a suite file")
                    try:
                        kind = load_scenario(candidate).kind
                    except ScenarioError:  # another config, not a scenario
                        continue
                    assert not kind.startswith("suite:"), f"{config}: {text} is a suite copy"
