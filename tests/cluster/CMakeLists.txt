# Running one study on many machines: shards, merge (label cluster).
ss_add_test(test_cluster_shard_plan SOURCES shard_plan_test.cpp LIBS ss_spec ss_execute_test_fixture LABELS cluster)
ss_add_test(test_cluster_merge_cli SOURCES merge_cli_test.cpp LIBS ss_execute_test_fixture ss_results fmt::fmt LABELS cluster)
