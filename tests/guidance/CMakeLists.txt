corridor_add_test(guidance_test
  SOURCES guidance_test.cc
  DEPENDS corridor::guidance)

# Issue 7 item 5: P, E and [E C; C^T P] stay symmetric PSD on long flights and extreme noise.
corridor_add_test(guidance_covariance_robustness_test
  SOURCES covariance_robustness_test.cc
  DEPENDS corridor::guidance)
