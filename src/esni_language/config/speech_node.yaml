# Parameters of the speech node (esni_language speech_node, node name `speech`).
speech:
  ros__parameters:
    knowledge_base: ''   # knowledge base YAML; empty: the one shipped with esni_core
    corpus: ''           # command corpus YAML; empty: the one shipped with esni_language
    mode: ngram          # language model: ngram, jsgf or default (general English)
    cache_dir: ''        # generated language model files; empty: $ESNI_CACHE_DIR or ~/.cache/esni
    nbest: 10            # n-best transcripts parsed to choose the one understood (1: best only)
    stream:
      idle_timeout: 0.5  # seconds without audio on esni/audio that end an open utterance [s]
      max_seconds: 30.0  # longest utterance kept from esni/audio [s]
    microphone:
      enabled: false     # also listen to a live input device (sounddevice + PortAudio)
      device: ''         # sounddevice input device name or index; empty: the default
