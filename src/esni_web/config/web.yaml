# Parameters of the web node (esni_web web_node, node name `web`).
web:
  ros__parameters:
    host: 127.0.0.1          # address of the page; any other than a loopback one needs a token
    port: 8080               # port of the page (0: any free port, printed at start)
    token: ''                # token the page needs; empty: none on loopback, else made and printed
    allowed_origins: ''      # comma-separated origins besides the page's own that may connect
    static_dir: ''           # the page's files; empty: the package's static/
    update_rate: 10.0        # map updates a page gets at most [Hz]
    max_message_bytes: 65536 # largest message a page may send [bytes]
    commands_per_minute: 20.0  # commands a page may send a minute on average (bursts of 5)
    foxglove:
      enabled: false         # also serve the ESNI topics on the Foxglove WebSocket protocol
      port: 8765             # port of the Foxglove server (0: any free port)
      host: 127.0.0.1        # its address; the Foxglove protocol has no token: keep it loopback
