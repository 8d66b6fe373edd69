# dart::balance: a dynamics filter for kinematic references: ZMP preview control on the
# cart-table (linear inverted pendulum) model and 2D support-polygon helpers (docs/balance.md).
dart_library(balance
  SOURCES src/cart_table.cc src/dare.cc src/preview_controller.cc src/support_polygon.cc
          src/zmp.cc
  DEPS dart::core Eigen3::Eigen
  PRIVATE_DEPS fmt::fmt)
