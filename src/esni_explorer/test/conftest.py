from esni_ros.testing import claim_domain_id

claim_domain_id()
