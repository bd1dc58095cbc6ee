from esni_ros.testing import isolate_test_process

isolate_test_process()
