# Parameters of the parser node (esni_language parser_node, node name `parser`).
parser:
  ros__parameters:
    knowledge_base: ''   # knowledge base YAML; empty: the one shipped with esni_core
    corpus: ''           # command corpus YAML; empty: the one shipped with esni_language
