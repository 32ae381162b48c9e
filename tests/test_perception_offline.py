"""Ultralytics runs with the network unavailable and never tries to reach it."""
import socket
import subprocess
import sys
import textwrap


def test_build_and_predict_without_network(tmp_path):
    # (training offline is covered by test_perception_train)
    # a fresh interpreter, so ultralytics' import-time probes are covered too
    script = textwrap.dedent(f"""
        import socket, json
        attempts = []
        def refuse(*a, **k):
            attempts.append(repr(a[:2]))
            raise OSError("network unavailable")
        socket.socket.connect = lambda self, *a, **k: refuse(*a)
        socket.socket.connect_ex = lambda self, *a, **k: refuse(*a)
        socket.create_connection = refuse
        socket.getaddrinfo = refuse
        socket.gethostbyname = refuse

        import numpy as np
        from instruct2act.perception import offline
        YOLO = offline.yolo_class()
        from ultralytics.utils import SETTINGS
        import ultralytics.utils as uu
        from ultralytics.nn.tasks import DetectionModel
        net = DetectionModel("yolov8n.yaml", nc=3, verbose=False)  # architecture only, three classes
        assert net.model[-1].nc == 3
        model = YOLO("yolov8n.yaml", task="detect")
        img = (np.random.default_rng(0).random((240, 320, 3)) * 255).astype(np.uint8)
        res = model.predict(img, imgsz=320, device="cpu", verbose=False)
        from ultralytics.utils.checks import check_font, check_pip_update_available
        font = check_font("Arial.ttf")
        upd = check_pip_update_available()
        print(json.dumps(dict(attempts=attempts, sync=SETTINGS["sync"], online=uu.ONLINE,
                              n=len(res), font=str(font), update=upd,
                              cfg=str(uu.USER_CONFIG_DIR))))
    """)
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr[-2000:]
    import json
    rep = json.loads(out.stdout.strip().splitlines()[-1])
    assert rep["attempts"] == []
    assert rep["sync"] is False and rep["online"] is False and rep["update"] is False
    assert rep["n"] == 1
    assert rep["font"].startswith(rep["cfg"])
