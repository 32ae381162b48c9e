"""`instruct2act train detector`: a tiny run from the architecture file, offline, with its card."""
import subprocess
import sys
import textwrap

import pytest

from instruct2act.perception import train
from instruct2act.perception.detector import DetectorError


def test_tiny_training_run_offline_gives_loadable_weights_and_a_card(tmp_path):
    # a fresh interpreter with the network unavailable: rendering, dataset checks, training, saving
    script = textwrap.dedent(f"""
        import socket
        def refuse(*a, **k):
            raise OSError("network unavailable")
        socket.socket.connect = lambda self, *a, **k: refuse()
        socket.create_connection = refuse
        socket.getaddrinfo = refuse
        from instruct2act.perception import train
        raise SystemExit(train.main(["--data", r"{tmp_path / 'data'}", "--scenes", "3", "--val-scenes", "1",
                                     "--views", "2", "--epochs", "1", "--batch", "4", "--workers", "0",
                                     "--run", r"{tmp_path / 'run'}", "--out", r"{tmp_path / 'w' / 'det.pt'}",
                                     "--calib-scenes", "2"], "instruct2act train detector"))
    """)
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-3000:]
    assert "network unavailable" not in out.stdout + out.stderr
    from instruct2act.perception.detector import YoloDetector

    det = YoloDetector(tmp_path / "w" / "det.pt")
    assert det.names[0] == "bottle" and len(det.names) == 12
    card = (tmp_path / "w" / "MODEL_CARD.md").read_text()
    assert "6 images from 3 randomised scenes" in card and "epochs run | 1" in card
    assert (tmp_path / "w" / "centre_offsets.json").is_file()
    assert (tmp_path / "run" / "weights" / "last.pt").is_file()  # what --resume continues from


def test_resume_without_a_checkpoint_is_bad_input(tmp_path):
    with pytest.raises(DetectorError, match="nothing to resume"):
        train.train(tmp_path / "data.yaml", epochs=1, resume=True, project=tmp_path, name="none")
    assert DetectorError.exit_code == 2


def test_missing_init_weights_are_bad_input(tmp_path):
    with pytest.raises(DetectorError, match="--init weights not found"):
        train.train(tmp_path / "data.yaml", epochs=1, init=str(tmp_path / "nope.pt"), project=tmp_path)


def test_init_weights_are_the_starting_point(tmp_path):
    # a short run from the shipped weights stays close to them; random initial weights would not
    import torch

    from instruct2act.perception import dataset
    from instruct2act.perception.detector import DEFAULT_WEIGHTS

    dataset.render_dataset(tmp_path / "data", n_scenes=2, n_val_scenes=1, views=2, seed=0, progress=False)
    run = train.train(tmp_path / "data" / "data.yaml", epochs=1, batch=4, workers=0,
                      init=str(DEFAULT_WEIGHTS), project=tmp_path, name="init")

    def flat(path):
        sd = torch.load(path, map_location="cpu", weights_only=False)["model"].float().state_dict()
        return torch.cat([v.flatten() for k, v in sd.items() if k.endswith(".conv.weight")])

    a, b = flat(DEFAULT_WEIGHTS), flat(run / "weights" / "last.pt")
    assert torch.nn.functional.cosine_similarity(a, b, dim=0) > 0.95
