"""plot_replay on a small hand-made cycles.jsonl."""
import plot_replay
from fixtures import make_cycles, write_cycles


def test_writes_readable_pngs(tmp_path):
    write_cycles(tmp_path, make_cycles(120))
    assert plot_replay.main([str(tmp_path)]) == 0
    for name in ("lateral", "resources", "profit", "speed"):
        p = tmp_path / f"{name}.png"
        data = p.read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000, name


def test_lateral_rows_follow_the_decisions():
    rows = plot_replay.lateral_rows(make_cycles(200))
    assert rows["cormp"][65] == "CLL" and rows["cormp"][135] == "CLR" and rows["cormp"][100] == "NLC"
    assert rows["driver"].count("CLL") == 10 and rows["sm1"].count("NLC") == 200
    runs = plot_replay.runs([0.1 * k for k in range(200)], rows["mobil"], 0.1)
    assert [(v, round(s, 1), round(d, 1)) for v, s, d in runs] == [("NLC", 0.0, 7.0), ("CLL", 7.0, 1.0),
                                                                   ("NLC", 8.0, 12.0)]


def test_missing_or_broken_input(tmp_path, capsys):
    assert plot_replay.main([str(tmp_path)]) == 2
    assert "no " in capsys.readouterr().err
    (tmp_path / "cycles.jsonl").write_text('{"t_s": 0, "decision": "KLS"}\nnot json\n')
    try:
        plot_replay.main([str(tmp_path)])
        raise AssertionError("expected SystemExit")
    except SystemExit as exc:
        assert "cycles.jsonl:2: not JSON" in str(exc)
