"""meshcat's server, bound to one address: `python -m sandbox.viewer.meshcat_server --host H`.

meshcat 0.3.2's own server (`meshcat.servers.zmqserver`) binds its ZeroMQ socket to 127.0.0.1 but
its web server to every interface (tornado's `listen(port)` with no address), so anyone on the
network could watch, whatever the URL it prints. This is the same bridge with its web server bound
to `--host` (127.0.0.1 by default) and its ZeroMQ socket on the loopback always (only the sandbox
process talks to it). It prints `zmq_url=` and `web_url=` lines, as meshcat's server does.
"""

from __future__ import annotations

import argparse

WILDCARDS = ("0.0.0.0", "::", "")  # every interface: the URL printed names the loopback


def bridge_class():
    from meshcat.servers.zmqserver import ZMQWebSocketBridge

    class BoundBridge(ZMQWebSocketBridge):
        def __init__(self, web_host: str):
            self.web_host = web_host  # make_app, called by the base __init__, reads it
            super().__init__(host="127.0.0.1")
            shown = "127.0.0.1" if web_host in WILDCARDS else web_host
            shown = f"[{shown}]" if ":" in shown else shown
            self.web_url = f"http://{shown}:{self.fileserver_port}/static/"

        def make_app(self):
            app = super().make_app()
            listen = app.listen
            app.listen = lambda port, **kwargs: listen(port, address=self.web_host, **kwargs)
            return app

    return BoundBridge


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0], allow_abbrev=False)
    parser.add_argument("--host", default="127.0.0.1")
    bridge = bridge_class()(parser.parse_args().host)
    print(f"zmq_url={bridge.zmq_url}", flush=True)
    print(f"web_url={bridge.web_url}", flush=True)
    try:
        bridge.run()
    except KeyboardInterrupt:
        pass


if __name__ == "__main__":
    main()
