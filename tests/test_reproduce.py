"""pchip.study.reproduce: a run that fails or is interrupted changes nothing and leaves nothing behind."""
import pytest

from pchip.study import figures, reproduce


def existing_outputs(out):
    (out / "results").mkdir(parents=True)
    (out / "figures").mkdir()
    (out / "results" / "section3.json").write_text('{"committed": true}\n')
    (out / "figures" / "fig1.png").write_bytes(b"committed figure")
    return {p: p.read_bytes() for p in out.rglob("*") if p.is_file()}


@pytest.mark.parametrize("error", [RuntimeError, KeyboardInterrupt])
def test_a_failed_run_leaves_every_output_as_it_was(tmp_path, monkeypatch, error):
    before = existing_outputs(tmp_path)
    real = figures.write_all

    def draw_then_fail(out_dir, progress=False):
        real(out_dir, progress)                 # the fresh figures exist in the staging folder ...
        raise error("stopped")                  # ... when the run stops

    monkeypatch.setattr(figures, "write_all", draw_then_fail)
    with pytest.raises(error):
        reproduce.run("quick", tmp_path, progress=False)
    after = {p: p.read_bytes() for p in tmp_path.rglob("*") if p.is_file()}
    assert after == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["figures", "results"]      # no staging folder


def test_an_unknown_scale_is_refused(tmp_path):
    with pytest.raises(ValueError, match="scale"):
        reproduce.run("huge", tmp_path)
    assert list(tmp_path.iterdir()) == []
