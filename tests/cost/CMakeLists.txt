# One executable for the cost module's headers (one test file per header).
laserseq_add_test(test_cost test_concepts.cpp test_metrics.cpp test_travel.cpp test_properties.cpp
                  test_metric_conformance.cpp)
