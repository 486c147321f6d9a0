# The installed package, used as a consumer would (examples/embed_transfer).
add_test(NAME InstallTree.ExampleBuildsAgainstTheInstalledPackageAndDesignsGuess52
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer_test.sh ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR})
set_tests_properties(InstallTree.ExampleBuildsAgainstTheInstalledPackageAndDesignsGuess52
                     PROPERTIES TIMEOUT 900)
