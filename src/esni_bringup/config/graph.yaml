# The ESNI graph, described once: `./esni up`, `./esni demo` and launch/esni.launch.py all
# start exactly these nodes. Each node runs as its own process:
#   package / executable  what `ros2 run` would start
#   params                params file, relative to the package's share directory
#   namespace             ROS namespace ('' = root; topics are /esni/...)
#   ready                 the services and actions that tell the node is up
nodes:
  - name: sim
    package: esni_sim
    executable: sim_node
    params: config/sim.yaml
    namespace: ''
    ready:
      services: [/esni/sim/move, /esni/sim/pickup, /esni/sim/drop, /esni/sim/reset,
                 /esni/sim/ground_truth]
  - name: explorer
    package: esni_explorer
    executable: explorer_node
    params: config/explorer.yaml
    namespace: ''
    ready:
      actions: [/esni/explore]
  - name: segmentation
    package: esni_segmentation
    executable: segmentation_node
    params: config/segmentation.yaml
    namespace: ''
    ready:
      topics: [/esni/sections]
  - name: navigator
    package: esni_navigator
    executable: navigator_node
    params: config/navigator.yaml
    namespace: ''
    ready:
      actions: [/esni/navigate]
  - name: commander
    package: esni_commander
    executable: commander_node
    params: config/commander.yaml
    namespace: ''
    ready:
      services: [/esni/parse_command]
      actions: [/esni/execute]
  - name: speech
    package: esni_language
    executable: speech_node
    params: config/speech_node.yaml
    namespace: ''
    ready:
      topics: [/esni/heard]
  - name: web
    package: esni_web
    executable: web_node
    params: config/web.yaml
    namespace: ''
    ready:
      topics: [/esni/command]
