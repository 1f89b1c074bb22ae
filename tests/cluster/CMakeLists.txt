# A campaign on a real Slurm: a one-node cluster started from Debian's packages with every
# file under the build tree (slurm-cluster.sh), a 40-run campaign through sbatch --array
# against the local runner, a task cancelled mid-run and the resubmission (label cluster).
# Missing packages are a failure naming the apt-get line (scripts/install-deps.sh installs them).
if(TARGET hexplorer-campaign)
  add_test(NAME CampaignOnSlurm
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm-cluster.sh --dir ${CMAKE_BINARY_DIR}/slurm-cluster --
      ${CMAKE_CURRENT_SOURCE_DIR}/campaign_on_slurm.sh $<TARGET_FILE:hexplorer-campaign>
      ${CMAKE_BINARY_DIR}/slurm-campaign)
  set_tests_properties(CampaignOnSlurm PROPERTIES LABELS cluster TIMEOUT 600 RESOURCE_LOCK slurm-cluster)
endif()
add_test(NAME SlurmClusterMissingMungeFails
  COMMAND bash -c "out=$(HEXPLORER_MUNGED=hexplorer-no-such-munged \"$0\" --dir \"$1\" -- true 2>&1); rc=$?; echo \"$out\"; [ $rc -eq 1 ] && grep -qF 'FAIL: slurm-cluster: hexplorer-no-such-munged not found; install them with: apt-get install slurmctld slurmd slurm-client munge' <<<\"$out\""
    ${CMAKE_CURRENT_SOURCE_DIR}/slurm-cluster.sh ${CMAKE_BINARY_DIR}/slurm-cluster-missing)
set_tests_properties(SlurmClusterMissingMungeFails PROPERTIES LABELS cluster TIMEOUT 60)
# The cluster comes up and goes down whatever the command does: a failing command's status
# is the script's, and no daemon of the cluster's folder is left running.
add_test(NAME SlurmClusterStopsAfterAFailure
  COMMAND bash -c "d=\"$1/slurm-cluster-stop\"; \"$0\" --dir \"$d\" -- bash -c 'sinfo -h -o %T | grep -q idle && exit 7'; rc=$?; [ $rc -eq 7 ] || { echo \"exit $rc, not 7\"; exit 1; }; for f in slurmd.pid slurmctld.pid munge/munged.pid; do p=$(cat \"$d/$f\"); kill -0 \"$p\" 2>/dev/null && { echo \"$f: $p still runs\"; exit 1; }; done; exit 0"
    ${CMAKE_CURRENT_SOURCE_DIR}/slurm-cluster.sh ${CMAKE_BINARY_DIR})
set_tests_properties(SlurmClusterStopsAfterAFailure PROPERTIES LABELS cluster TIMEOUT 120 RESOURCE_LOCK slurm-cluster)
