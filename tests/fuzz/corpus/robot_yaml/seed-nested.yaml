format_version: 1
name: [[[[[[[[[[1]]]]]]]]]]
