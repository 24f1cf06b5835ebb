// Text in the 3D view: a sprite (always facing the camera) with the text drawn on a canvas.
import { CanvasTexture, LinearFilter, SRGBColorSpace, Sprite, SpriteMaterial } from 'three';

const FONT = '600 44px system-ui, "DejaVu Sans", sans-serif';

/**
 * @param {string} text
 * @param {number} height  the label's height in world units
 * @param {{background?: string, colour?: string, border?: string, onTop?: boolean}} style
 *        onTop: drawn over everything (for markers inside the object, such as the centre of gravity)
 */
export function textSprite(text, height, style = {}) {
  const canvas = document.createElement('canvas');
  const ctx = canvas.getContext('2d');
  ctx.font = FONT;
  const pad = 14;
  const h = 64;
  const w = Math.max(h, Math.ceil(ctx.measureText(text).width) + 2 * pad);
  canvas.width = w;
  canvas.height = h;
  ctx.font = FONT;
  ctx.fillStyle = style.background ?? 'rgba(255,255,255,0.92)';
  ctx.strokeStyle = style.border ?? 'rgba(30,40,50,0.55)';
  ctx.lineWidth = 3;
  const r = h / 2 - 2;
  ctx.beginPath();
  ctx.moveTo(r + 2, 2);
  ctx.arcTo(w - 2, 2, w - 2, h - 2, r);
  ctx.arcTo(w - 2, h - 2, 2, h - 2, r);
  ctx.arcTo(2, h - 2, 2, 2, r);
  ctx.arcTo(2, 2, w - 2, 2, r);
  ctx.closePath();
  ctx.fill();
  ctx.stroke();
  ctx.fillStyle = style.colour ?? '#1d232a';
  ctx.textAlign = 'center';
  ctx.textBaseline = 'middle';
  ctx.fillText(text, w / 2, h / 2 + 2);

  const texture = new CanvasTexture(canvas);
  texture.colorSpace = SRGBColorSpace;
  texture.minFilter = LinearFilter;
  texture.generateMipmaps = false;
  const material = new SpriteMaterial({
    map: texture,
    transparent: true,
    depthTest: !style.onTop,
    depthWrite: false,
  });
  const sprite = new Sprite(material);
  sprite.scale.set((height * w) / h, height, 1);
  if (style.onTop) sprite.renderOrder = 20;
  return sprite;
}

/** A ring marker (canvas-drawn, facing the camera, drawn over everything). */
export function ringSprite(size, colour) {
  const canvas = document.createElement('canvas');
  canvas.width = canvas.height = 128;
  const ctx = canvas.getContext('2d');
  ctx.lineWidth = 12;
  ctx.strokeStyle = 'rgba(255,255,255,0.95)';
  ctx.beginPath();
  ctx.arc(64, 64, 50, 0, Math.PI * 2);
  ctx.stroke();
  ctx.lineWidth = 7;
  ctx.strokeStyle = colour;
  ctx.stroke();
  const texture = new CanvasTexture(canvas);
  texture.colorSpace = SRGBColorSpace;
  const sprite = new Sprite(new SpriteMaterial({ map: texture, transparent: true, depthTest: false, depthWrite: false }));
  sprite.scale.set(size, size, 1);
  sprite.renderOrder = 19;
  return sprite;
}
