#include "sdfmarch/scenes.hpp"

namespace sdfmarch {

Camera HeroScene::defaultCamera() { return Camera::orbit({0, 0.8f, 0}, 7, 35, 18, 45); }
Camera SphereGridScene::defaultCamera() { return Camera::orbit({0, 0.6f, 0}, 5, 30, 7, 60); }
Camera RingsScene::defaultCamera() { return Camera::orbit({0, 0.9f, 0}, 5.5f, 20, 25, 45); }

}  // namespace sdfmarch
