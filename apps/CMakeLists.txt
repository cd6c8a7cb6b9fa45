# The programs built on the libraries; the libraries never include anything here.
add_subdirectory(graspbench)
