"""`oqtools images` (oqtools.images): NVIDIA's FLIP of a run's images against the run's reference
or truth's, a lower-resolution image brought to the reference's size first, the error maps, and
the one-line error of a run without images."""
from conftest import oqtools
from oqtools import images
from synthetic import write_images_run


def test_flip_of_a_run(tmp_path):
    same = images.evaluate(write_images_run(tmp_path / "same", spot=False))
    assert [(r["method"], r["image"], r["against"], r["flip_mean"]) for r in same] == [("oq", "whitted", "groundtruth", 0.0)]
    spot = images.evaluate(write_images_run(tmp_path / "spot", reference="reference"), maps=True)
    assert len(spot) == 1 and spot[0]["against"] == "reference" and 0.0 < spot[0]["flip_mean"] < 0.2
    assert (tmp_path / "spot" / "images" / "room-oq-f0000-flip.png").is_file()
    # A half-resolution image is brought to the reference's size first.
    half = images.evaluate(write_images_run(tmp_path / "half", size=(16, 8), test_size=(8, 4)))
    assert half[0]["flip_mean"] > 0.0
    p = oqtools("images", tmp_path / "nothing")
    assert p.returncode == 2 and "no images/" in p.stderr and len(p.stderr.splitlines()) == 1
